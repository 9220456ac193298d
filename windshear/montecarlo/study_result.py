"""The Python front door to a Monte Carlo study: :class:`Study` runs one, :class:`StudyResult`
reads one back (``import windshear as ws``; ``ws.Study.from_toml(path).run(folder)``).

A study run from Python writes the same folder as ``windshear mc run CONFIG --out DIR``, with the
same numbers for the same seed whatever the threads, chunks or workers (the engine's common
random numbers), and the command line reads it (``windshear mc report DIR``) as Python reads the
command line's (:func:`load_study`).
"""

from __future__ import annotations

from pathlib import Path

from windshear.study.run_options import RunOptions

__all__ = ["Study", "StudyResult", "load_study", "case_frame"]


class Study:
    """A Monte Carlo study of escapes over random pilots and microbursts (docs/results.md).

    Parameters
    ----------
    config : StudyConfig
        The study (:func:`windshear.study.config.load_config`, or
        :func:`windshear.study.config.paper_study`).

    Examples
    --------
    >>> import windshear as ws
    >>> result = ws.Study.from_toml("examples/paper.toml", samples=4).run("out")  # doctest: +SKIP
    >>> result.cases[["strategy", "h_c_m", "pilot", "p_crash", "p_crash_low"]]  # doctest: +SKIP
    """

    def __init__(self, config):
        self.config = config

    @classmethod
    def from_toml(cls, path, **overrides) -> Study:
        """The study of a configuration file, with some settings changed.

        Parameters
        ----------
        path : str or pathlib.Path
            A study TOML file (docs/configuration.md).
        **overrides
            ``samples``, ``seed``, ``strategies``, ``airframe``, ... as
            :meth:`windshear.study.config.StudyConfig.with_overrides` takes them.

        Returns
        -------
        Study

        Raises
        ------
        ConfigError
            Naming the field and its allowed range, before anything is flown.
        """
        from windshear.study.config import load_config

        return cls(load_config(path).with_overrides(**overrides))

    def run(self, out, *, options: RunOptions | None = None) -> StudyResult:
        """Fly every case's samples into the folder ``out`` and read the result back.

        Parameters
        ----------
        out : str or pathlib.Path
            The study folder (refused if it holds another study; ``options.resume`` continues
            one of the same plan).
        options : RunOptions, optional
            Threads, chunks, backend, workers.

        Returns
        -------
        StudyResult

        Raises
        ------
        StudyIncomplete
            If some chunks failed after their retries (the finished ones are kept).
        """
        from windshear.montecarlo.study import run_study

        options = options or RunOptions()
        with options.study_arguments() as arguments:
            run_study(self.config, out, **arguments)
        return load_study(out)

    def __repr__(self) -> str:
        config = self.config
        names = ", ".join(s.name for s in config.strategies)
        cases = len(config.cases())
        return (f"Study({config.samples} samples, seed {config.seed}, strategies {names}, "
                f"{cases} case{'' if cases == 1 else 's'}, airframe {config.airframe.name!r})")


def _flat(case: dict) -> dict:
    """A case summary as one row: an interval ``x_ci`` as ``x_low`` and ``x_high``, a nested
    summary (the paired difference from pitch guidance) as ``name_key`` columns."""
    row = {}
    for key, value in case.items():
        if isinstance(value, dict):
            for inner, item in _flat(value).items():
                row[f"{key}_{inner}"] = item
        elif isinstance(value, (list, tuple)) and len(value) == 2 and (key == "ci"
                                                                         or "_ci" in key):
            stem = "" if key == "ci" else key.replace("_ci", "") + "_"
            row[f"{stem}low"], row[f"{stem}high"] = value
        else:
            row[key] = value
    return row


def case_frame(cases: list):
    """Case summaries as a pandas DataFrame, one row per case.

    Parameters
    ----------
    cases : list of dict
        :func:`windshear.montecarlo.report.case_summaries` (or their streamed equivalent).

    Returns
    -------
    pandas.DataFrame
        The summaries' columns; each 95 % interval ``p_crash_ci`` as ``p_crash_low`` and
        ``p_crash_high``; the paired difference from pitch guidance as ``crash_vs_pitch_*``.
    """
    import pandas as pd

    return pd.DataFrame([_flat(case) for case in cases])


class StudyResult:
    """A finished study folder, read back: its cases, its runs, its provenance, its figures.

    Parameters
    ----------
    folder : str or pathlib.Path
        The study folder (``windshear mc run ... --out DIR`` or :meth:`Study.run`).

    Attributes
    ----------
    folder : pathlib.Path
        The folder.
    metadata : dict
        ``metadata.json``: the configuration, seed, version, commit, model fingerprint,
        backend and the tables' checksums.
    """

    def __init__(self, folder):
        from windshear.study.table_records import verified_study

        self.folder = Path(folder)
        self.metadata = verified_study(self.folder, ("samples.csv",))
        self._cases = None
        self._escapes = None

    def case_summaries(self) -> list:
        """Every case's summary as the report gives it (one dict per case, as ``mc run
        --json`` prints them): n, P(crash), P(stall), P(loss of control) with their limits,
        the paired difference from pitch guidance, what was excluded and why.

        Returns
        -------
        list of dict
        """
        from windshear.montecarlo.report import streamed_case_summaries

        if self._cases is None:
            points = self.metadata.get("sampling", {}).get("points_per_scrambling", 0)
            self._cases = streamed_case_summaries(self.folder / "samples.csv",
                                                  points_per_scrambling=points)
        return self._cases

    @property
    def cases(self):
        """The per-case table (pandas DataFrame, :func:`case_frame`), limits as columns."""
        return case_frame(self.case_summaries())

    @property
    def runs(self):
        """The per-run table (pandas DataFrame, one row per run, every sampled parameter and
        outcome; :func:`windshear.montecarlo.columnar.load_study_frame`)."""
        from windshear.montecarlo.columnar import load_study_frame

        return load_study_frame(self.folder)

    def write_figures(self, out_dir=None) -> list:
        """Draw the counterparts of the paper's Figs. 5-10 and 12 that the study's cases allow.

        Parameters
        ----------
        out_dir : str or pathlib.Path, optional
            Folder for the PNG files (default: ``figures`` in the study folder).

        Returns
        -------
        list of pathlib.Path
            The figures written.
        """
        from windshear.montecarlo.figures import write_study_figures

        out_dir = self.folder / "figures" if out_dir is None else Path(out_dir)
        return write_study_figures(self.folder / "samples.csv", out_dir, self.case_summaries())

    def plot(self, figure: str):
        """One of the study's figures (the paper's Figs. 5-10 and 12), drawn, for a notebook.

        Parameters
        ----------
        figure : str
            Its name, as :meth:`write_figures` names its file (``"fig05_p_crash_pilot.png"``)
            or by its number alone (``"fig05"``, ``"fig06"`` ... ``"fig12"``).

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        ValueError
            If there is no such figure, or the study's cases do not allow it (it lacks the
            strategies, or the runs with or without the pilot, the figure compares).
        """
        from windshear.montecarlo.figures import (
            figure_file_name,
            streamed_cdf_escapes,
            study_figure,
        )

        name = figure_file_name(figure)
        if self._escapes is None:
            self._escapes = streamed_cdf_escapes(self.folder / "samples.csv")
        fig = study_figure(name, self.case_summaries(), self._escapes)
        if fig is None:
            raise ValueError(f"figure {name}: this study's cases do not allow it (it lacks the "
                             "strategies or the runs with or without the pilot it compares)")
        return fig

    def to_html(self, path, conclusions: dict | None = None) -> Path:
        """Write the study as one self-contained HTML page (the per-case table with limits,
        the figures inline, the conclusions if given, the provenance), which opens without
        windshear (:func:`windshear.montecarlo.html_report.study_html`).

        Parameters
        ----------
        path : str or pathlib.Path
            The page to write.
        conclusions : dict, optional
            ``mc conclusions``' result (its conclusions.json) to show too.

        Returns
        -------
        pathlib.Path
            The page.
        """
        from windshear.montecarlo.html_report import study_html
        from windshear.study.files import atomic_write_text

        path = Path(path)
        page = study_html(self.folder / "samples.csv", self.case_summaries(), self.metadata,
                          conclusions)
        atomic_write_text(path, page)
        return path

    def __repr__(self) -> str:
        m = self.metadata
        return (f"StudyResult({str(self.folder)!r}: {m['samples']} samples, seed {m['seed']}, "
                f"{m['runs']} runs, windshear {m['windshear_version']})")

    def _repr_html_(self) -> str:
        shown = ["strategy", "h_c_m", "pilot", "n", "p_crash", "p_crash_low", "p_crash_high",
                 "p_stall", "n_no_alarm"]
        frame = self.cases
        table = frame[[c for c in shown if c in frame]].to_html(index=False,
                                                                float_format="{:.3f}".format)
        return f"<p>{self!r}</p>{table}"


def load_study(folder) -> StudyResult:
    """Read a finished study folder (checked against its recorded checksums).

    Parameters
    ----------
    folder : str or pathlib.Path
        The study folder.

    Returns
    -------
    StudyResult

    Raises
    ------
    StudyFolderError
        If the folder holds no finished study or a table does not match its record.
    """
    return StudyResult(folder)
