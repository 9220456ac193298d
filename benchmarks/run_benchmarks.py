"""Speed and memory of the closed loop, and IPOPT's effort per optimal solve (``make bench``).

Measures, on the same closed loop and encounter: the compiled-C map, CasADi's VM map, a Python
loop over the step Function, and scipy's solve_ivp per sample (the aircraft with its controls
held by a zero-order hold, as a lower bound on what a scipy-based simulator costs). Prints runs
per second, microseconds per simulated second and the ratios, and the peak memory of the batch
call at two sample counts (it must not grow with the number of samples: chunks bound it).
"""

from __future__ import annotations

import json
import subprocess
import sys
import time

import numpy as np

from windshear.guidance.compiled_run import compiled_loop
from windshear.guidance.settings import GuidanceSettings
from windshear.montecarlo.batch import BatchRunner
from windshear.montecarlo.codegen import find_compiler, load_compiled
from windshear.study.config import config_from_dict
from windshear.study.sampling import draw_sample
from windshear.symbolic.airframe import load_airframe


def timed(function, repeat=1):
    start = time.perf_counter()
    for _ in range(repeat):
        function()
    return (time.perf_counter() - start) / repeat


def main(samples: int = 40, threads: int = 2) -> dict:
    settings = GuidanceSettings()
    loop, step, run = compiled_loop(load_airframe(), settings)
    config = config_from_dict({"study": {"samples": samples, "seed": 1}})
    batch_samples = [draw_sample(config, i) for i in range(samples)]
    case = config.cases()[1]  # dive, pilot
    simulated = settings.final_time_s
    results = {}
    vm = BatchRunner(loop, run, threads)
    trims = vm.prepare(batch_samples)
    results["vm_map"] = timed(lambda: vm.evaluate(*case, batch_samples, trims)) / samples
    if find_compiler():
        c = BatchRunner(loop, load_compiled(run), threads)
        c.evaluate(*case, batch_samples[:2], trims[:2])
        results["c_map"] = timed(lambda: c.evaluate(*case, batch_samples, trims)) / samples
    from windshear.guidance.run_setup import initial_conditions, run_parameters

    z0, trim = initial_conditions(loop, batch_samples[0]["microburst"], batch_samples[0]["pilot"])
    p, _ = run_parameters(case[0], case[1], batch_samples[0]["microburst"], batch_samples[0]["pilot"],
                          settings, trim.throttle)
    noise = np.repeat(batch_samples[0]["noise"], settings.substeps, axis=1)

    def python_loop():
        z = z0
        for k in range(settings.steps):
            z = step(z, noise[:, k], p)

    results["python_loop"] = timed(python_loop)
    results["scipy_solve_ivp"] = scipy_reference(loop, trim)
    report = {"runs_per_second": {k: 1.0 / v for k, v in results.items()},
              "us_per_simulated_second": {k: 1e6 * v / simulated for k, v in results.items()},
              "ratio_to_fastest": {k: v / min(results.values()) for k, v in results.items()},
              "threads": threads, "samples": samples,
              "peak_memory_mb": {n: peak_memory(n) for n in (100, 400)}}
    study_runs = 21000
    best = min(results.values())
    report["paper_study_estimate_s"] = study_runs * best
    report["optimal"] = optimal_solves()
    report["study_backends"] = study_backends()
    return report


def study_backends(samples: int = 200) -> dict:
    """Runs per second of one study in-process (2 threads) and on a 2-worker Dask LocalCluster."""
    import tempfile

    from windshear.montecarlo.study import run_study
    from windshear.study.executors import DaskExecutor, LocalExecutor

    config = config_from_dict({"study": {"samples": samples, "strategies": ["pitch", "dive"],
                                         "commanded_altitudes_m": [40], "pilot": [True]}})
    runs = 2 * samples
    timings = {}
    for name, make, threads in (("in_process_2_threads", LocalExecutor, 2),
                                ("dask_local_cluster_2_workers", lambda: DaskExecutor(workers=2), 1)):
        executor = make()
        try:
            start = time.perf_counter()
            run_study(config, tempfile.mkdtemp(), threads=threads, chunk_size=50, progress=False,
                      executor=executor)
            timings[name] = runs / (time.perf_counter() - start)
        finally:
            executor.close()
    return {"runs_per_second": timings, "runs": runs}


def optimal_solves() -> dict:
    """IPOPT iterations and wall time of the abort landing (k = 1) and one optimal escape."""
    from windshear.optimal.abort_landing import solve_abort_landing
    from windshear.optimal.strategy_benchmark import escape_benchmark

    report = {}
    for intervals in (100, 200):
        start = time.perf_counter()
        solution = solve_abort_landing(1.0, intervals=intervals)
        report[f"abort_landing_k1_{intervals}_intervals"] = {
            "iterations": solution.iterations, "ipopt_s": solution.solve_time_s,
            "wall_s": time.perf_counter() - start, "h_min_ft": solution.h_min_ft}
    for intervals in (50, 100):
        start = time.perf_counter()
        result = escape_benchmark(intervals=intervals)
        report[f"escape_default_{intervals}_intervals"] = {
            "iterations": result["iterations"], "ipopt_s": result["solve_time_s"],
            "wall_s_with_six_simulations": time.perf_counter() - start,
            "h_min_opt_m": result["h_min_opt_m"]}
    return report


def scipy_reference(loop, trim) -> float:
    """solve_ivp (RK45, rtol 1e-6) of the aircraft alone, controls held at trim, 60 s."""
    from scipy.integrate import solve_ivp

    f = loop.aircraft.dynamics_function()
    microburst = [2.0, 2.0, 2000.0, -1500.0, 0.0]
    controls = np.concatenate([trim.controls[:3], [1.0]])

    def rhs(_, x):
        return np.array(f(x, controls, microburst)).ravel()

    return timed(lambda: solve_ivp(rhs, (0.0, 60.0), trim.state, rtol=1e-6, atol=1e-6))


def peak_memory(samples: int) -> float:
    """Peak resident memory (MB) of a fresh process running one chunked case over ``samples``."""
    code = (
        "import resource\n"
        "from windshear.study.config import config_from_dict\n"
        "from windshear.montecarlo.study import run_study\n"
        "import tempfile\n"
        f"c = config_from_dict({{'study': {{'samples': {samples}, 'strategies': ['pitch'],"
        " 'pilot': [True]}})\n"
        "run_study(c, tempfile.mkdtemp(), threads=2, chunk_size=100, progress=False)\n"
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


if __name__ == "__main__":
    report = main()
    print(json.dumps(report, indent=2))
