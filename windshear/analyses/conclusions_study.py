"""``mc conclusions`` as an analysis (issue 35's protocol): :func:`run_conclusions` tests the
paper's conclusions (a)-(f), Fig. 6's values and Fig. 11's outcomes on several study folders
pooled, and returns a :class:`ConclusionsResult` that writes ``conclusions.json``.

The hypotheses are :mod:`windshear.analyses.conclusions`'; the pooling and its checks
:mod:`windshear.analyses.conclusion_report` and :mod:`windshear.analyses.pooling`; Fig. 11 is flown
again per folder with that folder's own model (:mod:`windshear.analyses.fig11`), one task per
folder, in this process or on Dask workers.
"""

from __future__ import annotations

import sys
from pathlib import Path

from windshear.study.analysis_result import AnalysisResult
from windshear.study.plan import StudyFolderError
from windshear.study.run_options import RunOptions

__all__ = ["RESULT_FILE", "Fig11Error", "ConclusionsResult", "study_frames", "run_conclusions"]

RESULT_FILE = "conclusions.json"
"""What ``mc conclusions --out DIR`` writes into DIR."""


class Fig11Error(RuntimeError):
    """Fig. 11 could not be flown for some folders (after the executor's retries)."""


class ConclusionsResult(AnalysisResult):
    """The conclusions checked on pooled seeds (:func:`run_conclusions`): ``conclusions.json``'s
    content, which writes ``conclusions.md``
    (:func:`windshear.analyses.conclusion_report.markdown_summary`).

    Parameters
    ----------
    content : dict
        conclusions.json's content.
    folder : str or pathlib.Path, optional
        Where its files are (set by :meth:`write`).
    """

    kind = "conclusions"
    json_name = RESULT_FILE
    files = (RESULT_FILE, "conclusions.md")

    def _tables(self) -> dict:
        from windshear.analyses.conclusion_report import markdown_summary

        return {"conclusions.md": markdown_summary(self) + "\n"}


def study_frames(folders) -> dict:
    """Each finished study folder's per-run frame, by folder name.

    Parameters
    ----------
    folders : sequence of str or pathlib.Path
        Independent seeds of one study, each once, with distinct names.

    Returns
    -------
    dict
        ``{folder name: pandas.DataFrame}`` (:func:`windshear.montecarlo.load_study_frame`).

    Raises
    ------
    StudyFolderError
        A folder that holds no finished study, one given twice, or two of one name.
    """
    from windshear.montecarlo import load_study_frame

    frames, resolved = {}, {}
    for text in folders:
        folder = Path(text)
        if not (folder / "metadata.json").exists():
            raise StudyFolderError(f"{folder} is not a finished study folder (no metadata.json); "
                                   f"run 'windshear mc run CONFIG --out {folder}'")
        real = folder.resolve()
        if real in resolved:
            raise StudyFolderError(f"{resolved[real]} and {folder} are the same folder; give "
                                   f"each seed's folder once")
        resolved[real] = folder
        if folder.name in frames:
            raise StudyFolderError(f"two study folders are named {folder.name}; give distinct "
                                   f"names")
        frames[folder.name] = load_study_frame(folder)
    return frames


def _fig11(frames: dict, options: RunOptions, noise_count: int) -> dict:
    """Fig. 11's counts per folder, each flown with its folder's model on its noise seeds."""
    from windshear.analyses.fig11 import Fig11Task, fly_fig11_task

    tasks = [Fig11Task(name, frame.attrs["windshear"]["configuration"],
                       frame.attrs["windshear"]["seed"], noise_count, options.backend,
                       options.threads_per_process) for name, frame in frames.items()]
    if options.progress:
        print(f"Fig. 11: {len(tasks)} folders x 3 encounters x {noise_count} noise seeds x 2",
              file=sys.stderr, flush=True)
    result, failures = {}, []
    with options.opened_executor() as executor:
        for task, counts, error in executor.run(fly_fig11_task, tasks):
            if error is not None:
                failures.append(f"{task.name}: {error.strip().splitlines()[-1]}")
            result[task.name] = counts
    if failures:
        raise Fig11Error(f"Fig. 11 could not be flown for {'; '.join(failures)}")
    return {name: result[name] for name in frames}


def run_conclusions(folders, out=None, *, options: RunOptions | None = None,
                    confidence: float = 0.95, margin: float = 0.05,
                    fig11_noise_count: int = 20) -> ConclusionsResult:
    """Test the paper's conclusions on the runs of every study folder pooled.

    Parameters
    ----------
    folders : sequence of str or pathlib.Path
        Independent seeds of one study (:func:`study_frames`).
    out : str or pathlib.Path, optional
        Folder for conclusions.json and conclusions.md.
    options : RunOptions, optional
        Backend, threads, workers and progress of Fig. 11's flights.
    confidence : float
        Level of every interval, in [0.5, 1).
    margin : float
        Equivalence margin, a difference of probabilities in (0, 0.5).
    fig11_noise_count : int
        Noise realisations of each Fig. 11 encounter per folder (0 skips Fig. 11).

    Returns
    -------
    ConclusionsResult

    Raises
    ------
    ValueError
        A confidence or margin out of its range (before anything is read).
    PoolingError
        Folders that cannot be pooled (another configuration or model), before any flight.
    Fig11Error
        If Fig. 11 could not be flown for a folder.
    """
    from windshear.analyses.conclusion_report import check_folders
    from windshear.analyses.pooling import check_poolable

    if not 0.5 <= confidence < 1.0:
        raise ValueError(f"confidence = {confidence:g} is out of range; allowed [0.5, 1)")
    if not 0.0 < margin < 0.5:
        raise ValueError(f"margin = {margin:g} is out of range; allowed (0, 0.5)")
    options = options or RunOptions()
    frames = study_frames(folders)
    check_poolable({name: frame.attrs.get("windshear", {}) for name, frame in frames.items()})
    if out is not None:
        ConclusionsResult.claim(out)
    fig11 = _fig11(frames, options, fig11_noise_count) if fig11_noise_count else None
    result = ConclusionsResult(check_folders(frames, confidence, margin, fig11))
    if out is not None:
        result.write(out)
    return result
