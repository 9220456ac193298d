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
from windshear.montecarlo.batch import BatchRunner
from windshear.montecarlo.codegen import compiled_or_vm
from windshear.montecarlo.config import StudyConfig
from windshear.montecarlo.interrupt import deferred_interrupt
from windshear.montecarlo.results import (
    SAMPLE_COLUMNS,
    atomic_write_text,
    read_samples,
    rows_to_csv,
    write_json,
)
from windshear.montecarlo.sampling import draw_sample
from windshear.symbolic.airframe import load_airframe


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


def run_study(config: StudyConfig, out_dir, threads: int = 1, chunk_size: int = 100,
              use_c: bool | None = None, resume: bool = False, progress: bool = True) -> dict:
    """Run the study and write its files; returns the metadata dictionary."""
    out_dir = Path(out_dir)
    chunks_dir = out_dir / "chunks"
    chunks_dir.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    loop, _, run = compiled_loop(load_airframe(), config.settings)
    function, backend = compiled_or_vm(run, use_c)
    build_s = time.perf_counter() - started
    runner = BatchRunner(loop, function, threads)
    cases = config.cases()
    starts = list(range(0, config.samples, chunk_size))
    todo = []
    for start in starts:
        for case in cases:
            path = chunks_dir / f"chunk{start:08d}_{case_key(*case)}.csv"
            if not (resume and path.exists()):
                todo.append((start, case, path))
    bar = Progress(sum(min(chunk_size, config.samples - s) for s, _, _ in todo), progress)
    compute_started = time.perf_counter()
    current_start, samples, trims = None, None, None
    with deferred_interrupt() as interrupted:
        for start, (strategy, h_c, pilot_on), path in todo:
            if start != current_start:
                indices = range(start, min(start + chunk_size, config.samples))
                samples = [draw_sample(config, i) for i in indices]
                trims = runner.prepare(samples)
                current_start = start
            columns = runner.evaluate(strategy, h_c, pilot_on, samples, trims)
            rows = [_row(start + j, strategy, h_c, pilot_on, sample, columns, j)
                    for j, sample in enumerate(samples)]
            atomic_write_text(path, rows_to_csv(rows))
            bar.advance(len(samples), case_key(strategy, h_c, pilot_on))
            if interrupted():
                raise KeyboardInterrupt("interrupted")
    compute_s = time.perf_counter() - compute_started
    table = merge_chunks(chunks_dir, cases)
    n_runs = len(table)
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
        "configuration": config.raw,
        "settings": config.settings.as_dict(),
        "cases": len(cases),
        "runs": n_runs,
        "timings_s": {"build": build_s, "compute": compute_s,
                      "total": time.perf_counter() - started},
        "common_random_numbers": True,
    }
    write_json(out_dir / "metadata.json", metadata)
    return metadata


def _row(index, strategy, h_c, pilot_on, sample, columns, j) -> dict:
    pilot = sample["pilot"].as_dict()
    theta = sample["theta"]
    row = {"sample": index, "strategy": strategy.label, "h_c_m": h_c, "pilot": pilot_on,
           "f_r": theta[0], "f_h": theta[1], "D_m": theta[2], "x_c_m": theta[3],
           "y_c_m": theta[4], **pilot}
    for name in SAMPLE_COLUMNS[14:]:
        row[name] = columns[name][j]
    return row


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
