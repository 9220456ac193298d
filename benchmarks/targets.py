"""Issue 12's speed and memory targets, and issue 36's rare-event targets, each measured and
reported as met or not (``make bench``).

Every row runs the command a user runs, in a fresh process, and reads its wall time and peak
resident memory from the operating system (``RUSAGE_CHILDREN``). The kernel rows count the
compiled step's instructions and time the compiled map at 1 and 2 threads.

Run:  python benchmarks/targets.py [--full] [--json FILE]

``--full`` adds the slow rows: peak memory at 10,000 samples, the 30-encounter regret study and
issue 36's importance-sampling estimate (together over an hour on 2 cores). Without it the first
two say "not measured" and the estimate is the stored one (docs/data/rare/), said so in its row.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAPER = str(ROOT / "examples" / "paper.toml")


def command(args: list[str]) -> dict:
    """Wall time (s) and peak RSS (MB) of ``python -m windshear ARGS`` in its own process."""
    probe = ("import resource, subprocess, sys, time\n"
             "start = time.perf_counter()\n"
             "subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL)\n"
             "wall = time.perf_counter() - start\n"
             "rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024\n"
             "print(wall, rss)\n")
    out = subprocess.run([sys.executable, "-c", probe, sys.executable, "-m", "windshear", *args],
                         capture_output=True, text=True, check=True).stdout.split()
    return {"wall_s": float(out[-2]), "peak_rss_mb": float(out[-1])}


def study(samples: int) -> dict:
    with tempfile.TemporaryDirectory() as folder:
        return command(["mc", "run", PAPER, "--samples", str(samples), "--out", folder, "--json"])


def kernel(tables: dict | None = None) -> dict:
    """Instructions per step and microseconds per step per core of the compiled map, for the
    paper's study or with some of its tables replaced (another microburst model, turbulence)."""
    from windshear.guidance.compiled_run import compiled_loop
    from windshear.montecarlo.batch import BatchRunner
    from windshear.montecarlo.codegen import load_compiled
    from windshear.study.config import config_from_dict
    from windshear.study.sampling import draw_sample

    config = config_from_dict({"study": {"samples": 40, "seed": 1}, **(tables or {})})
    loop, step, run = compiled_loop(config.airframe, config.settings)
    samples = [draw_sample(config, i) for i in range(40)]
    case = config.cases()[1]
    steps = config.settings.steps
    report = {"instructions_per_step": step.n_instructions()}
    compiled = load_compiled(run)
    for threads in (1, 2):
        runner = BatchRunner(loop, compiled, threads)
        trims = runner.prepare(samples)
        runner.evaluate(*case, samples[:2], trims[:2])
        start = time.perf_counter()
        runner.evaluate(*case, samples, trims)
        elapsed = time.perf_counter() - start
        report[f"us_per_step_per_core_{threads}_threads"] = 1e6 * elapsed * threads / (40 * steps)
        report[f"runs_per_second_{threads}_threads"] = 40 / elapsed
    report["thread_scaling"] = (report["runs_per_second_2_threads"]
                                / report["runs_per_second_1_threads"])
    return report


def stand_in_us_per_step(steps: int = 20_000) -> float:
    """Microseconds per step of a fixed 13-state RK4 stand-in kernel, compiled like the study.

    Issue 23's machine-independent unit: the study's cost is divided by this kernel's, timed in
    the same run. The kernel is a damped chain of pendulum-like states (sines and products, about
    the transcendental density of the aircraft's right-hand side), folded over ``steps`` steps.
    """
    import casadi as ca

    from windshear.montecarlo.codegen import load_compiled
    from windshear.symbolic.integrators import rk4_step

    x = ca.SX.sym("x", 13)

    def derivative(state):
        shifted = ca.vertcat(state[1:], state[0])
        return -0.1 * state + ca.sin(shifted) - 0.01 * state * shifted

    step = ca.Function("stand_in_step", [x], [rk4_step(derivative, x, 0.01)])
    kernel = load_compiled(step.fold(steps))
    start_state = ca.DM.ones(13) * 0.1
    kernel(start_state)
    start = time.perf_counter()
    kernel(start_state)
    return 1e6 * (time.perf_counter() - start) / steps


def rows(full: bool) -> list[dict]:
    """The table of the issue, measured: (what, value, unit, target, met)."""
    table = []

    def add(what, value, unit, target, met, note=""):
        table.append({"what": what, "value": value, "unit": unit, "target": target,
                      "met": met, "note": note})

    paper = study(500)
    add("mc run examples/paper.toml (21,000 runs)", paper["wall_s"], "s", "<= 30 s",
        paper["wall_s"] <= 30.0)
    # issue 23: the study in stand-in steps per simulated 0.02 s (two 0.01 s steps per run-step),
    # on 2 cores: wall time x 2 cores / (runs x 3,000 simulated 0.02 s) / the stand-in's step
    stand_in = stand_in_us_per_step()
    per_step = 1e6 * paper["wall_s"] * 2 / (21_000 * 3_000) / stand_in
    add("stand-in kernel, 13-state RK4 step (compiled)", stand_in, "us", "(unit)", None)
    add("mc run examples/paper.toml in stand-in steps per simulated 0.02 s", per_step, "",
        "<= 0.75 (issue 23)", per_step <= 0.75)
    # issue 25 (the paper's strategies through the plug-in API no slower than 0.8's integer
    # codes) is measured back to back against a checkout of 0.8 (docs/validation.md): the
    # stand-in does not normalise a busy machine well enough to compare with a stored number
    add("the same on 0.8 (integer-coded strategies), quiet machine", 2.155, "",
        "(reference for issue 25)", None)
    small, large = study(100), study(1000)
    add("peak memory of mc run, 100 samples", small["peak_rss_mb"], "MB", "(reference)", None)
    add("peak memory of mc run, 1,000 samples", large["peak_rss_mb"], "MB",
        "flat: within 10 % of 100 samples", large["peak_rss_mb"] <= 1.1 * small["peak_rss_mb"])
    if full:
        huge = study(10000)
        add("peak memory of mc run, 10,000 samples", huge["peak_rss_mb"], "MB",
            "within 10 % of 1,000 samples", huge["peak_rss_mb"] <= 1.1 * large["peak_rss_mb"])
    else:
        add("peak memory of mc run, 10,000 samples", None, "MB", "within 10 % of 1,000 samples",
            None, "not measured (--full)")
    landing = command(["optimal", "abort-landing", "--k", "1.0", "--json"])
    add("optimal abort-landing --k 1.0", landing["wall_s"], "s", "<= 2 s", landing["wall_s"] <= 2.0)
    escape = command(["optimal", "escape", "--fr", "2", "--fh", "2", "--json"])
    add("optimal escape --fr 2 --fh 2", escape["wall_s"], "s", "<= 8 s (issue 23; 5 s issue 12)",
        escape["wall_s"] <= 8.0)
    if full:
        with tempfile.TemporaryDirectory() as folder:
            regret = command(["optimal", "regret", "--samples", "30", "--seed", "0", "--out", folder,
                              "--workers", "2", "--quiet", "--json"])
        add("optimal regret --samples 30 --workers 2", regret["wall_s"], "s",
            "<= 180 s (issue 23; 120 s issue 12)", regret["wall_s"] <= 180.0)
    else:
        add("optimal regret --samples 30 --workers 2", None, "s",
            "<= 180 s (issue 23; 120 s issue 12)", None, "not measured (--full)")
    numbers = kernel()
    add("instructions per step (SX)", numbers["instructions_per_step"], "", "(reported)", None)
    for threads in (1, 2):
        add(f"us per step per core, {threads} thread(s)",
            numbers[f"us_per_step_per_core_{threads}_threads"], "us", "(reported)", None)
    add("thread scaling, 2 vs 1 threads", numbers["thread_scaling"], "x", "(reported)", None)
    rare_rows(add, full)
    for label, tables in MODEL_VARIANTS.items():
        numbers = kernel(tables)
        add(f"{label}: instructions per step", numbers["instructions_per_step"], "",
            "(reported)", None)
        add(f"{label}: us per step per core, 2 threads",
            numbers["us_per_step_per_core_2_threads"], "us", "(reported)", None)
    return table


RARE = ROOT / "docs" / "data" / "rare"


def _design_point_command(config: str, *extra: str) -> list:
    return ["mc", "rare", str(ROOT / "examples" / config), "--strategy", "dive", "--hc", "40",
            "--method", "design-point", "--samples-per-level", "2000", "--repeat", "8", *extra,
            "--quiet", "--json"]


RARE_CASES = {"weak": _design_point_command("rare_microbursts.toml"),
              "weaker": _design_point_command("rarer_microbursts.toml"),
              "weaker, pilot": _design_point_command("rarer_microbursts.toml", "--pilot", "sample")}
"""Issue 36's targets: dive guidance at 40 m in weak microbursts (about 1e-4) and in weaker ones
(about 1e-6), without and with the pilot, by importance sampling at the design point."""
RARE_STORED = {"weak": "rare_dive_design_point.json",
               "weaker": "rarer_dive_design_point.json",
               "weaker, pilot": "rarer_dive_pilot_design_point.json"}
"""Each case's stored design-point run."""


def rare_estimate(case: str, full: bool) -> tuple:
    """The design-point estimate of a case of :data:`RARE_CASES`: flown now with ``full``
    (about 20,000 runs, some 3 min on 2 cores), else the stored one."""
    if not full:
        return json.loads((RARE / RARE_STORED[case]).read_text()), "stored"
    with tempfile.TemporaryDirectory() as folder:
        subprocess.run([sys.executable, "-m", "windshear", *RARE_CASES[case], "--out", folder],
                       stdout=subprocess.DEVNULL, check=False)
        return json.loads((Path(folder) / "rare.json").read_text()), "measured"


def rare_rows(add, full: bool) -> None:
    """Issue 36's targets for ``mc rare --method design-point``, each met or not."""
    from windshear.analyses.rare_method_tables import agreement, noise_share

    subset = json.loads((RARE / "rare_dive.json").read_text())
    low, high = subset["mean"]["ci"]
    estimate, how = rare_estimate("weak", full)
    mean, usable = estimate["mean"], estimate["usable"]
    inside = usable and low <= mean["p"] <= high
    add("mc rare --method design-point, dive 40 m, weak microbursts: estimate", mean["p"], "",
        f"inside subset simulation's [{low:.3g}, {high:.3g}]", inside,
        f"({how}; Welch's t against it: p = {agreement(estimate, subset)['p_value']:.2f})")
    add("  the CoV of its mean", mean["cov"], "", "<= 0.1", usable and mean["cov"] <= 0.1,
        f"({how})")
    plain = estimate["plain_mc_runs_same_cov"]
    add(f"  its runs, everything included (plain Monte Carlo: {plain:,.0f})", estimate["runs"],
        "", "<= 20,000 and 25x fewer",
        usable and estimate["runs"] <= 20_000 and plain >= 25 * estimate["runs"], f"({how})")
    weaker, how = rare_estimate("weaker", full)
    reference = json.loads((RARE / "rarer_dive.json").read_text())
    small = bool(weaker["usable"]) and weaker["mean"]["cov"] <= 0.2 and weaker["runs"] <= 50_000
    welch = agreement(weaker, reference)["p_value"] if reference["usable"] else None
    agrees = welch is not None and welch >= 0.05
    add("a case near 1e-6 (examples/rarer_microbursts.toml): CoV <= 0.2 in <= 50,000 runs",
        weaker["mean"]["p"], "", "met", small, f"({how}; CoV {weaker['mean']['cov']:.3f}, "
        f"{weaker['runs']:,} runs)")
    add("  agreeing with subset simulation", reference["mean"]["p"], "", "usable, Welch p >= 0.05",
        agrees, "(stored; " + (f"Welch's t: p = {welch:.2g})" if welch is not None else
                               "subset simulation's estimate is not usable)"))
    pilot, how = rare_estimate("weaker, pilot", full)
    share = noise_share(pilot)["share"] if pilot["usable"] else None
    add("  with the pilot: CoV <= 0.2 in <= 50,000 runs, the noise's share (I^2) stated", share,
        "", "met", bool(pilot["usable"]) and pilot["mean"]["cov"] <= 0.2
        and pilot["runs"] <= 50_000, f"({how}; P = {pilot['mean']['p']:.3g}, CoV "
        f"{pilot['mean']['cov']:.3f}, {pilot['runs']:,} runs)")


MODEL_VARIANTS = {"Oseguera-Bowles microburst": {"microburst": {"model": "oseguera-bowles"}},
                  "Vicroy microburst": {"microburst": {"model": "vicroy"}},
                  "moderate Dryden turbulence": {"turbulence": {"intensity": "moderate"}}}
"""Model variants of issue 14 whose cost per step the benchmark reports beside the paper's."""


def markdown(table: list[dict] | dict) -> str:
    """The rows as the Markdown table of docs/validation.md (``table``: the rows, or the stored
    JSON with its provenance and ``rows``)."""
    table = table["rows"] if isinstance(table, dict) else table
    lines = ["| what | measured | target | met |", "|---|---|---|---|"]
    for row in table:
        value = "-" if row["value"] is None else f"{row['value']:.4g} {row['unit']}".strip()
        met = {True: "yes", False: "no", None: "-"}[row["met"]]
        lines.append(f"| {row['what']} | {value} | {row['target']} | {met} {row['note']} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="also the slow rows (about an hour)")
    parser.add_argument("--json", metavar="FILE", help="also write the rows as JSON")
    args = parser.parse_args()
    table = rows(args.full)
    print(markdown(table))
    if args.json:
        from windshear.study.fingerprint import provenance

        Path(args.json).write_text(json.dumps({**provenance(), "rows": table}, indent=1))


if __name__ == "__main__":
    main()
