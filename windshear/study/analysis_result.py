"""What every analysis returns (issue 35's protocol): its result as the dictionary of its
folder's JSON, which writes its files and draws its figures.

``run_<analysis>(config, out, *, options, **parameters)`` returns a subclass of
:class:`AnalysisResult`: ``result["variants"]`` reads the JSON's content as before,
``result.write(folder)`` writes the JSON, its tables (CSV, markdown) and its figures,
``result.plot(name)`` draws one figure for a notebook, and a notebook shows the result with
its figures inline. The analysis itself writes through :meth:`AnalysisResult.write`, so the
files in its folder and those a result writes elsewhere are the same by construction.
"""

from __future__ import annotations

import base64
import html
from pathlib import Path

__all__ = ["AnalysisResult"]


class AnalysisResult(dict):
    """An analysis's result: the content of its JSON file, with its tables and figures.

    Parameters
    ----------
    content : dict
        What the analysis writes to its JSON file.
    folder : str or pathlib.Path, optional
        Where its files are (set by :meth:`write`).

    Attributes
    ----------
    kind : str
        The analysis, also its folder's role (:data:`windshear.study.owned_files.ROLES`).
    json_name : str or None
        Its JSON file.
    files : tuple of str
        Every file the analysis may write into its folder (checked by :meth:`claim` before
        anything runs, and by :meth:`write`).
    dpi : int
        Resolution of its PNG figures.
    folder : pathlib.Path or None
        The folder last written.

    Notes
    -----
    A subclass names its files: its ``_figures()`` maps each figure's file to the function
    drawing it, its ``_tables()`` each table's file to its text.
    """

    kind = "analysis"
    json_name: str | None = None
    files: tuple = ()
    dpi = 130

    def __init__(self, content: dict, folder=None):
        super().__init__(content)
        self.folder = None if folder is None else Path(folder)

    @classmethod
    def claim(cls, folder) -> None:
        """Claim ``folder`` for this analysis before anything runs: refuse a folder of another
        role, or one holding a file of :attr:`files` that windshear did not write.

        Parameters
        ----------
        folder : str or pathlib.Path
            The analysis's folder.
        """
        from windshear.study.owned_files import claim_role, refuse_foreign

        refuse_foreign(Path(folder) / name for name in cls.files)
        claim_role(folder, cls.kind)

    def _figures(self) -> dict:
        """``{file name: function drawing it}``: a subclass's figures (none here)."""
        return {}

    def _tables(self) -> dict:
        """``{file name: text}``: a subclass's tables made from the content (none here)."""
        return {}

    def figure_names(self) -> list:
        """The figure files this result draws.

        Returns
        -------
        list of str
            PNG file names.
        """
        return list(self._figures())

    def draw(self, name: str):
        """Draw one of :meth:`figure_names`, not saved.

        Parameters
        ----------
        name : str
            The figure's file name.

        Returns
        -------
        matplotlib.figure.Figure
        """
        figures = self._figures()
        if name not in figures:
            raise ValueError(f"{type(self).__name__} draws no figure {name!r}")
        return figures[name]()

    def text_files(self) -> dict:
        """The tables made from the content.

        Returns
        -------
        dict
            ``{file name: text}`` (CSV, markdown).
        """
        return self._tables()

    def file_names(self) -> list:
        """Every file :meth:`write` writes.

        Returns
        -------
        list of str
        """
        json_names = [self.json_name] if self.json_name else []
        return [*json_names, *self.text_files(), *self.figure_names()]

    @property
    def figures(self) -> list:
        """The figure files in :attr:`folder` (empty before :meth:`write`)."""
        if self.folder is None:
            return []
        return [self.folder / name for name in self.figure_names()]

    def plot(self, name: str | None = None):
        """One figure, drawn for a notebook.

        Parameters
        ----------
        name : str, optional
            One of :meth:`figure_names` (default the first).

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        ValueError
            If the result has no such figure.
        """
        names = self.figure_names()
        if name is None and names:
            name = names[0]
        if name not in names:
            raise ValueError(f"{self.kind} result: no figure {name!r}; it draws "
                             f"{', '.join(names) or 'none'}")
        return self.draw(name)

    def write(self, folder=None) -> list:
        """Write the JSON, the tables and the figures into ``folder``.

        Parameters
        ----------
        folder : str or pathlib.Path, optional
            Default the result's own :attr:`folder`. A folder of another role, or one holding
            a file of the same name that windshear did not write, is refused.

        Returns
        -------
        list of pathlib.Path
            The files written.
        """
        from windshear.study.owned_files import (
            save_owned_figure,
            write_owned_json,
            write_owned_text,
        )
        from windshear.symbolic.plotting import headless_pyplot

        folder = Path(folder) if folder is not None else self.folder
        if folder is None:
            raise ValueError(f"{self.kind} result: give the folder to write into")
        undeclared = sorted(set(self.file_names()) - set(self.files))
        if undeclared:  # a subclass's files must be claimable before its analysis runs
            raise ValueError(f"{type(self).__name__} writes {', '.join(undeclared)}, not in its "
                             f"files")
        self.claim(folder)
        folder.mkdir(parents=True, exist_ok=True)
        written = []
        if self.json_name:
            write_owned_json(folder / self.json_name, dict(self))
            written.append(folder / self.json_name)
        for name, text in self.text_files().items():
            write_owned_text(folder / name, text)
            written.append(folder / name)
        plt = headless_pyplot()
        for name in self.figure_names():
            figure = self.draw(name)
            save_owned_figure(figure, folder / name, dpi=self.dpi)
            plt.close(figure)
            written.append(folder / name)
        self.folder = folder
        return written

    def __repr__(self) -> str:
        where = "" if self.folder is None else f" in {str(self.folder)!r}"
        figures = ", ".join(self.figure_names()) or "none"
        return (f"{type(self).__name__}({self.kind}{where}: {', '.join(sorted(self))}; "
                f"figures {figures})")

    def _repr_html_(self) -> str:
        images = "".join(
            f'<img alt="{html.escape(f.stem)}" style="max-width:48%" src="data:image/png;base64,'
            f'{base64.b64encode(f.read_bytes()).decode("ascii")}">' for f in self.figures
            if f.suffix == ".png" and f.exists())
        return f"<p>{html.escape(repr(self))}</p>{images}"
