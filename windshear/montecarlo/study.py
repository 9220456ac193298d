"""Run a Monte Carlo study: every case over every sample, chunk by chunk.

Each finished (chunk, case) block is written atomically to ``DIR/chunks/`` as it completes, so
an interrupted run loses nothing already computed; ``resume=True`` computes only the missing
blocks. At the end the blocks are merged into ``DIR/samples.csv`` (sorted by case and sample,
so the table is identical whatever the chunking or threads) and ``DIR/metadata.json`` records
the configuration, seed, versions, backend and timings.
"""

from __future__ import annotations

import math
import platform
import sys
import time
from pathlib import Path

import casadi as ca
import numpy as np

import windshear
from windshear.guidance.simulate import compiled_loop
from windshear.montecarlo.chunks import ChunkTask, compute_chunk
from windshear.montecarlo.codegen import compiled_or_vm
from windshear.montecarlo.config import StudyConfig
from windshear.montecarlo.executors import LocalExecutor
from windshear.montecarlo.interrupt import deferred_interrupt
from windshear.montecarlo.plan import claim_folder
from windshear.montecarlo.results import atomic_write_text, read_samples, write_json


def case_key(strategy, h_c, pilot_on) -> str:
    altitude = "na" if math.isnan(h_c) else f"{h_c:g}"
    return f"{strategy.label}_hc{altitude}_{'pilot' if pilot_on else 'nopilot'}"


class Progress:
    """One self-overwriting line on stderr: runs done, rate, time left."""

    def __init__(self, total: int, enabled: bool = True, unit: str = "runs"):
        self.total, self.done, self.start = total, 0, time.perf_counter()
        self.unit = unit
        self.enabled = enabled and total > 0

    def advance(self, n: int, label: str = "") -> None:
        self.done += n
        if not self.enabled:
            return
        elapsed = time.perf_counter() - self.start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else math.inf
        width = 30
        filled = int(width * self.done / self.total)
        sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} "
                         f"{self.unit}, {rate:.3g}/s, {left:.0f} s left {label:<28s}")
        sys.stderr.flush()
        if self.done >= self.total:
            sys.stderr.write("\n")


class StudyIncomplete(RuntimeError):
    """Some chunks kept failing after their retries; everything else is on disk.

    ``failures`` is a list of {"samples": "a-b", "error": text}.
    """

    def __init__(self, out_dir, failures):
        self.failures = failures
        super().__init__(f"{len(failures)} chunk(s) failed after retries (first: "
                         f"{failures[0]['samples']}: {failures[0]['error'].strip().splitlines()[-1]}); "
                         f"the others are kept in {out_dir}/chunks and listed in metadata.json. "
                         f"Run again with --resume to retry only the missing chunks.")


def plan_tasks(config: StudyConfig, chunks_dir: Path, chunk_size: int, use_c: bool,
               threads: int, resume: bool) -> list:
    """One task per block of samples, holding only the cases whose chunk file is missing."""
    tasks = []
    for start in range(0, config.samples, chunk_size):
        stop = min(start + chunk_size, config.samples)
        cases = tuple(case for case in config.cases()
                      if not (resume and chunk_path(chunks_dir, start, case).exists()))
        if cases:
            tasks.append(ChunkTask(config, start, stop, cases, use_c, threads))
    return tasks


def chunk_path(chunks_dir: Path, start: int, case) -> Path:
    return chunks_dir / f"chunk{start:08d}_{case_key(*case)}.csv"


def run_study(config: StudyConfig, out_dir, threads: int = 1, chunk_size: int = 100,
              use_c: bool | None = None, resume: bool = False, progress: bool = True,
              executor=None) -> dict:
    """Run the study and write its files; returns the metadata dictionary.

    ``executor`` runs the chunk tasks (default: :class:`LocalExecutor`, in this process; a
    :class:`windshear.montecarlo.executors.DaskExecutor` sends them to a cluster). Each finished
    chunk is written atomically as it arrives. Raises :class:`StudyIncomplete` if some chunks
    failed after their retries, KeyboardInterrupt on Ctrl-C (finished chunks are kept).
    """
    out_dir = Path(out_dir)
    chunks_dir = out_dir / "chunks"
    started = time.perf_counter()
    executor = executor if executor is not None else LocalExecutor()
    # decide the backend here, once, so every worker computes with the same one
    loop, _, run = compiled_loop(config.airframe, config.settings)
    _, backend = compiled_or_vm(run, use_c)
    build_s = time.perf_counter() - started
    cases = config.cases()
    claim_folder(chunks_dir, {
        "windshear_version": windshear.__version__, "seed": config.seed,
        "samples": config.samples, "chunk_size": chunk_size, "backend": backend,
        "configuration": config.raw, "settings": config.settings.as_dict(),
        "cases": [case_key(*case) for case in cases]}, resume)
    tasks = plan_tasks(config, chunks_dir, chunk_size, backend == "c", threads, resume)
    bar = Progress(sum(t.runs for t in tasks), progress)
    compute_started = time.perf_counter()
    failures = []
    with deferred_interrupt() as interrupted:
        for task, texts, error in executor.run(compute_chunk, tasks):
            if error is not None:
                failures.append({"samples": f"{task.start}-{task.stop - 1}", "error": error})
            else:
                for k, case in enumerate(task.cases):
                    atomic_write_text(chunk_path(chunks_dir, task.start, case), texts[k])
            bar.advance(task.runs, task.label())
            if interrupted():
                raise KeyboardInterrupt("interrupted")
    compute_s = time.perf_counter() - compute_started
    metadata = {
        "windshear_version": windshear.__version__,
        "casadi_version": ca.__version__,
        "numpy_version": np.__version__,
        "python_version": platform.python_version(),
        "platform": platform.platform(),
        "seed": config.seed,
        "samples": config.samples,
        "threads": threads,
        "chunk_size": chunk_size,
        "backend": backend,
        "executor": executor.name,
        "retries": executor.retries,
        "retried_tasks": executor.retried,
        "failed_chunks": failures,
        "configuration": config.raw,
        "settings": config.settings.as_dict(),
        "cases": len(cases),
        "timings_s": {"build": build_s, "compute": compute_s,
                      "total": time.perf_counter() - started},
        "common_random_numbers": True,
    }
    if failures:
        write_json(out_dir / "metadata.json", {**metadata, "complete": False})
        raise StudyIncomplete(out_dir, failures)
    metadata["runs"] = len(merge_chunks(chunks_dir, cases))
    metadata["complete"] = True
    write_json(out_dir / "metadata.json", metadata)
    return metadata


def merge_chunks(chunks_dir: Path, cases) -> list:
    """Merge the chunk files into samples.csv, ordered by case then sample."""
    lines_by_case = {case_key(*c): [] for c in cases}
    header = None
    for path in sorted(chunks_dir.glob("chunk*.csv")):
        key = path.stem.split("_", 1)[1]
        if key not in lines_by_case:
            continue
        lines = path.read_text().splitlines()
        header = lines[0]
        lines_by_case[key].extend(lines[1:])
    merged = []
    for case in cases:
        rows = lines_by_case[case_key(*case)]
        rows.sort(key=lambda line: int(line.split(",", 1)[0]))
        merged.extend(rows)
    if header is not None:
        atomic_write_text(chunks_dir.parent / "samples.csv", header + "\n" + "\n".join(merged)
                          + "\n")
    return merged


def load_study(out_dir) -> tuple[dict, dict]:
    import json

    out_dir = Path(out_dir)
    with open(out_dir / "metadata.json") as stream:
        metadata = json.load(stream)
    return read_samples(out_dir / "samples.csv"), metadata
