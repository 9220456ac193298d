"""Named blocks of a flat state or parameter vector (so code says ``z["mode"]``, not ``z[47]``)."""

from __future__ import annotations

import casadi as ca
import numpy as np

__all__ = ["Layout"]


class Layout:
    """An ordered set of named blocks with sizes.

    Parameters
    ----------
    blocks : sequence of (str, int)
        Block names and sizes, in order.
    """

    def __init__(self, blocks):
        self.sizes = dict(blocks)
        self.slices = {}
        start = 0
        for name, size in self.sizes.items():
            self.slices[name] = slice(start, start + size)
            start += size
        self.size = start

    def split(self, vector) -> dict:
        """Dictionary of the blocks of a CasADi or numpy vector (scalars for size-1 blocks).

        Parameters
        ----------
        vector : casadi.SX, casadi.MX or numpy.ndarray
            A vector of the layout's total size (a numpy array may have columns).

        Returns
        -------
        dict
            Block name to its part of the vector.
        """
        parts = {}
        for name, part in self.slices.items():
            block = vector[part]
            parts[name] = block[0] if self.sizes[name] == 1 else block
        return parts

    def join(self, parts: dict):
        """Flat CasADi vector from a dictionary of blocks (all names required).

        Parameters
        ----------
        parts : dict
            Block name to value (CasADi or numbers).

        Returns
        -------
        casadi.SX or casadi.MX
            The flat vector.
        """
        missing = set(self.sizes) - set(parts)
        if missing:
            raise KeyError(f"missing blocks: {sorted(missing)}")
        return ca.vertcat(*[parts[name] for name in self.sizes])

    def join_numeric(self, parts: dict) -> np.ndarray:
        """Flat numpy vector from a dictionary of blocks (all names required).

        Parameters
        ----------
        parts : dict
            Block name to number or array.

        Returns
        -------
        numpy.ndarray
            The flat vector.
        """
        vector = np.zeros(self.size)
        for name, part in self.slices.items():
            vector[part] = np.asarray(parts[name], dtype=float).ravel()
        return vector
