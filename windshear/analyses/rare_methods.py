"""The estimators of ``mc rare --method`` (a module of names only, so that the command line
lists them without loading the model)."""

from __future__ import annotations

__all__ = ["METHODS"]

METHODS = {"subset": "subset simulation (OpenTURNS SubsetSampling)",
           "importance": "cross-entropy importance sampling (OpenTURNS "
                         "StandardSpaceCrossEntropyImportanceSampling)"}
"""Each method's name and what the result calls it."""
