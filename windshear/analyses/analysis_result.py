"""What every analysis returns (issue 35's protocol): its result as the dictionary it wrote to
its folder's JSON, with the folder and the figures the library drew there.

``run_sweep``, ``run_robustness`` and ``run_sensitivity`` return one; the command line only
prints it. Being the JSON's own dictionary, it reads as before (``result["variants"]``), and a
notebook shows it with its figures inline.
"""

from __future__ import annotations

import base64
import html
from pathlib import Path

__all__ = ["AnalysisResult"]


class AnalysisResult(dict):
    """An analysis's result: the content of its JSON file, its folder and its figures.

    Parameters
    ----------
    content : dict
        What the analysis wrote to its JSON file.
    kind : str
        The analysis (``"sweep"``, ``"robustness"``, ``"sensitivity"``).
    folder : str or pathlib.Path
        Where its files are.
    figures : list of pathlib.Path
        The figures the analysis drew in ``folder``.

    Attributes
    ----------
    kind : str
    folder : pathlib.Path
    figures : list of pathlib.Path
    """

    def __init__(self, content: dict, kind: str, folder, figures: list):
        super().__init__(content)
        self.kind = kind
        self.folder = Path(folder)
        self.figures = [Path(f) for f in figures]

    def __repr__(self) -> str:
        return (f"{type(self).__name__}({self.kind} in {str(self.folder)!r}: "
                f"{', '.join(sorted(self))}; figures {', '.join(f.name for f in self.figures)})")

    def _repr_html_(self) -> str:
        images = "".join(
            f'<img alt="{html.escape(f.stem)}" style="max-width:48%" src="data:image/png;base64,'
            f'{base64.b64encode(f.read_bytes()).decode("ascii")}">' for f in self.figures
            if f.suffix == ".png" and f.exists())
        return f"<p>{html.escape(repr(self))}</p>{images}"
