"""``windshear mc run|report|paper|sensitivity|sweep|robustness``: Monte Carlo studies."""

from __future__ import annotations

import functools
import math
import sys
from pathlib import Path

from windshear.cli.common import (
    SEED,
    UserError,
    add_airframe_argument,
    add_backend_argument,
    add_executor_arguments,
    add_out_folder,
    add_quiet_argument,
    add_resume_argument,
    add_seed_argument,
    add_strategy_argument,
    add_threads_argument,
    command_group,
    command_prefix,
    config_with_airframe,
    config_with_strategies,
    executor_from,
    integer_in,
    name_list,
    output_dir,
    output_file,
    print_json,
    set_handler,
)

__all__ = [
    "StudyInterrupted",
    "register",
    "excluded",
    "sweep_handler",
    "robustness_handler",
    "print_robustness_table",
    "run_handler",
    "sensitivity_handler",
    "paper_handler",
    "report_handler",
    "design_handler",
]



class StudyInterrupted(KeyboardInterrupt):
    """Ctrl-C during a study: finished chunks are on disk; says how to resume."""

    def __init__(self, chunks: str):
        super().__init__(f"interrupted; the finished chunks are kept in {chunks}. "
                         f"Run the same command again with --resume to compute only the rest.")


def register(subparsers) -> None:
    sub = command_group(subparsers, "mc", "Monte Carlo over pilots and microbursts",
                        "Monte Carlo studies (paper Secs. V-VI).")
    _register_run(sub)
    _register_report(sub)
    _register_paper(sub)
    _register_sensitivity(sub)
    _register_sweep(sub)
    _register_robustness(sub)
    _register_design(sub)

    from windshear.cli import conclusions_command, rare_command

    rare_command.register(sub)
    conclusions_command.register(sub)


def _register_design(sub) -> None:
    design = sub.add_parser(
        "design", help="design an escape for the pilot population and check it out of sample",
        description="Choose the [design] parameters of CONFIG's escape (at least two, within "
                    "their ranges) to minimise P(crash) or P(h_min < 15 m) on the study's "
                    "encounters (differential evolution, common random numbers), then fly the "
                    "chosen design and the study's strategies on fresh encounters (the "
                    "validation seed). Writes DIR/design.json; every candidate is a study "
                    "folder in DIR/candidates.")
    design.add_argument("config", metavar="CONFIG", help="study configuration with [design]")
    _common(design, samples_help="encounters per candidate design")
    design.add_argument("--budget", type=integer_in(4, 10_000), metavar="K",
                        help="candidate designs, 4 to 10000 (default: the configuration's)")
    design.add_argument("--validation-seed", type=SEED, metavar="S",
                        help="seed of the out-of-sample encounters, pilots and noise, 0 to 2^63 "
                             "- 1 (default: the configuration's [design] validation_seed)")
    design.add_argument("--regret", metavar="FOLDER",
                        help="a folder of windshear optimal regret: also fly the design on its "
                             "encounters, against their optimal escapes (design.json's regret)")
    set_handler(design, design_handler)


def _register_run(sub) -> None:
    run = sub.add_parser("run", help="run a study from a TOML configuration",
                         description="Run every case (strategy x h_c x pilot) of CONFIG over "
                                     "its samples; write DIR/samples.csv and DIR/metadata.json.")
    run.add_argument("config", metavar="CONFIG", help="study configuration (examples/paper.toml)")
    _common(run, samples_help="samples per case; with --target-ci, the most it may fly")
    run.add_argument("--target-ci", type=float, metavar="H",
                     help="stop at this precision: add samples until every case's 95 %% "
                          "interval of P(crash) has a half-width of at most H (0 < H < 0.5); "
                          "with sampling = \"rqmc\", Stein's two stages over scramblings "
                          "(docs/precision.md)")
    run.add_argument("--target-step", type=integer_in(1, 10_000_000), default=100, metavar="N",
                     help="with --target-ci, samples added between checks, 1 to 10^7; a multiple of "
                          "--chunk (default 100; under RQMC the stages are Stein's, and --chunk "
                          "must divide the points of a scrambling)")
    run.add_argument("--figures", action="store_true",
                     help="also draw the paper's Figs. 5-10 and 12 into DIR/figures (what 'mc "
                          "paper' always does)")
    set_handler(run, run_handler)


def _register_report(sub) -> None:
    report = sub.add_parser("report", help="statistics and figures of a finished study",
                            description="Per-case P(crash), P(stall) with 95 % limits "
                                        "(Clopper-Pearson and Anderson-Burstein).")
    report.add_argument("dir", metavar="DIR", help="output folder of 'windshear mc run'")
    report.add_argument("--figures", type=output_dir, metavar="FIGDIR", help="write Figs. 5-10, 12 here")
    report.add_argument("--html", type=output_file, metavar="FILE",
                        help="also write the study as one self-contained HTML page (table with "
                             "limits, figures inline, provenance) that opens without windshear")
    report.add_argument("--json", action="store_true", help="print one JSON object")
    set_handler(report, report_handler)


def _register_paper(sub) -> None:
    paper = sub.add_parser("paper", help="the paper's whole study, with its figures",
                           description="Pitch; dive and altitude at h_c = 10..100 m; with and "
                                       "without the pilot: the study examples/paper.toml writes "
                                       "out (seed 20070301, 500 samples), with its figures in "
                                       "DIR/figures: 'mc run examples/paper.toml --figures'.")
    paper.add_argument("config", metavar="CONFIG", nargs="?",
                       help="fly this study instead of the paper's (default: the paper's)")
    _common(paper)
    set_handler(paper, paper_handler)


def _register_sensitivity(sub) -> None:
    from windshear.analyses.sensitivity_design import DEFAULT_BASE_SAMPLES

    sensitivity = sub.add_parser(
        "sensitivity", help="global sensitivity of h_min and crash to every uncertain input",
        description="Sobol' indices (or delta, PAWN) of h_min and PAWN of the crash indicator "
                    "for every case of CONFIG, over the microburst's and the pilot's parameters "
                    "and any [uncertain] model parameter (SALib); the pilot's noise is common "
                    "per base sample. Writes DIR/indices.csv, DIR/sensitivity.json and "
                    "DIR/sensitivity.png.")
    sensitivity.add_argument("config", metavar="CONFIG", help="study configuration")
    sensitivity.add_argument("--method", choices=("sobol", "delta", "pawn"), default="sobol",
                             help="measure of h_min (default sobol: S1 and ST)")
    _common(sensitivity, samples_help="base samples N (Sobol': N (D + 2) runs per case, a power "
                                      "of 2 is best; delta, pawn: N runs per case)",
            samples_default=f"{DEFAULT_BASE_SAMPLES}, not the configuration's samples")
    set_handler(sensitivity, sensitivity_handler)


def _register_sweep(sub) -> None:
    from windshear.guidance.strategies import PAPER_STRATEGIES
    from windshear.study.config import SWEEP_AXES

    # the paper's strategies' declared parameters, as their declarations give them
    declared = ", ".join(f"{s.name}.{p.name}" for s in PAPER_STRATEGIES for p in s.parameters)
    sweep = sub.add_parser(
        "sweep", help="the study once per value of the strategy parameters CONFIG sweeps",
        description="Run CONFIG once per point of its [sweep] axes, each a strategy's declared "
                    f"parameter as \"STRATEGY.PARAMETER\": the paper's strategies' {declared} "
                    f"(settings, also by their [simulation] names {', '.join(SWEEP_AXES)}; the "
                    "escape pitch target is shared by the three), or a plug-in or literature "
                    "strategy's, e.g. \"flight-path.flight_path_deg\" (docs/strategies.md), with "
                    "the same samples, each in DIR/variant_KK; report P(crash) per case and its "
                    "paired difference from the configuration's own setting. Writes "
                    "DIR/sweep.json, DIR/sweep.csv and DIR/sweep.png.")
    sweep.add_argument("config", metavar="CONFIG", help="study configuration with [sweep]")
    _common(sweep)
    set_handler(sweep, sweep_handler)


def _register_robustness(sub) -> None:
    robustness = sub.add_parser(
        "robustness", help="does the ranking of the strategies survive other models?",
        description="Run CONFIG and each of its [robustness.variants] (another microburst model, "
                    "turbulence, pilot-parameter families, any model table) with the same "
                    "samples, each in DIR/NAME (DIR/base for CONFIG itself). Per variant: "
                    "P(crash) per case, the paired difference of every pair of strategies with "
                    "its 95 % interval, the ranking; across variants: which verdicts hold, "
                    "weaken or flip. Writes DIR/robustness.json, DIR/pairs.csv and "
                    "DIR/robustness_pilot.png, DIR/robustness_no_pilot.png.")
    robustness.add_argument("config", metavar="CONFIG",
                            help="study configuration with [robustness.variants]")
    robustness.add_argument("--variants", metavar="NAMES", type=name_list,
                            help="comma-separated subset of the declared variants (default: all)")
    _common(robustness)
    set_handler(robustness, robustness_handler)



def _common(parser, samples_help: str = "samples per case",
            samples_default: str = "the configuration's") -> None:
    add_out_folder(parser, "the study", required=True)
    from windshear.study.study_fields import study_field

    declared = study_field("samples")
    parser.add_argument("--samples", type=integer_in(int(declared.low), int(declared.high)),
                        metavar="N", help=f"{samples_help}; {declared.low:g} to "
                                          f"{declared.high:,.0f} (default: {samples_default})")
    add_seed_argument(parser)
    add_strategy_argument(parser, "fly this strategy instead of the configuration's; repeat it "
                          "for several", repeat=True)
    add_airframe_argument(parser)
    add_threads_argument(parser, default=None,
                         where="default 2 in-process, 1 per Dask worker")
    from windshear.study.run_options import RUN_OPTION_RANGES, RunOptions

    low, high = RUN_OPTION_RANGES["chunk_size"]
    default = RunOptions.chunk_size
    parser.add_argument("--chunk", type=integer_in(low, high), default=default, metavar="N",
                        help=f"samples per batch call, {low} to {high}; bounds memory (default "
                             f"{default})")
    add_backend_argument(parser)
    add_resume_argument(parser, "chunks")
    add_executor_arguments(parser, "chunks")
    add_quiet_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")


def _load(path):
    from windshear.study.config import ConfigError, load_config

    try:
        return load_config(path)
    except ConfigError as error:
        raise UserError(str(error)) from None


def _override(config, args, designing: bool = False):
    config = config_with_airframe(config, getattr(args, "airframe", None))
    if getattr(args, "strategy", None):
        config = config_with_strategies(config, args.strategy, designing)
    changes = {}
    if args.samples is not None:
        changes["samples"] = args.samples
    if args.seed is not None:
        changes["seed"] = args.seed
    return config.replace(**changes) if changes else config


def _run_chunked(args, run, chunks: str | None = None):
    """``run(options=RunOptions(...))`` with this command's executor and options; None
    (reported on stderr) when some chunks failed after their retries. Ctrl-C says how to
    resume and where the finished chunks are (``chunks``, default DIR/chunks)."""
    from windshear.montecarlo.study import StudyIncomplete
    from windshear.study.run_options import RunOptions

    executor = executor_from(args)
    options = RunOptions(threads=args.threads, chunk_size=args.chunk, backend=args.backend,
                         resume=args.resume, progress=not args.quiet, executor=executor)
    try:
        return run(options=options)
    except KeyboardInterrupt:
        raise StudyInterrupted(chunks or f"{Path(args.out) / 'chunks'}") from None
    except StudyIncomplete as error:
        print(f"{command_prefix(args)}: {error}", file=sys.stderr)
        return None
    finally:
        executor.close()


def _one_study(config, out, target=None, *, options):
    """One study (to a precision ``target`` if given) run with :class:`RunOptions`."""
    from windshear.montecarlo.study import run_precision_study, run_study

    with options.study_arguments() as arguments:
        if target is None:
            return run_study(config, out, **arguments)
        return run_precision_study(config, target, out, **arguments)


def _execute(config, args, figures_dir=None, target=None) -> int:
    from windshear.montecarlo.report import streamed_case_summaries

    if figures_dir is not None:
        from windshear.montecarlo.figures import FIGURE_NAMES
        from windshear.study.owned_files import refuse_foreign

        refuse_foreign(Path(figures_dir) / name for name in FIGURE_NAMES)
    run = functools.partial(_one_study, config, args.out, target)
    metadata = _run_chunked(args, run)
    if metadata is None:
        return 1
    for entry in metadata.get("recomputed_chunks", []):
        print(f"{command_prefix(args)}: chunk {entry['chunk']} was recomputed: {entry['problem']}",
              file=sys.stderr)
    # one case in memory at a time: the summary and figures of a study of any size
    cases = streamed_case_summaries(Path(args.out) / "samples.csv",
                                    points_per_scrambling=_points(metadata))
    if figures_dir is not None:
        from windshear.montecarlo.figures import write_study_figures

        written = write_study_figures(Path(args.out) / "samples.csv", figures_dir, cases)
        if not args.json:
            print(f"figures: {', '.join(str(p) for p in written)}")
    _emit(cases, metadata, args.json, Path(args.out))
    return _no_outcome_status(args, cases)


def _emit(cases, metadata, as_json, out_dir) -> None:
    summary = {"cases": [_clean(c) for c in cases], "seed": metadata["seed"],
               "samples": metadata["samples"], "estimator": _estimator(metadata),
               "backend": metadata["backend"], "runs": metadata["runs"],
               "windshear_version": metadata["windshear_version"],
               "git_commit": metadata.get("git_commit"),
               "model_fingerprint": metadata.get("model_fingerprint"),
               "common_random_numbers": True, "out": str(out_dir),
               **({"target": metadata["target"]} if "target" in metadata else {})}
    if as_json:
        print_json(summary)
        return
    # a plug-in's name may be longer than the paper's strategies'
    width = max([9, *(len(c["strategy"]) for c in cases)])
    print(f"{'strategy':>{width}s} {'h_c':>5s} {'pilot':>6s} {'n':>5s} {'P(crash) [95%]':>24s} "
          f"{'+-':>6s} {'P(LOC)':>7s} {'P(stall)':>9s} {'no alarm':>8s} {'lost':>5s} "
          f"{'excluded':>8s}")
    for c in cases:
        h_c = "-" if c["h_c_m"] is None else f"{c['h_c_m']:g}"
        lo, hi = c["p_crash_ci"]
        numbers = (f"{c['p_crash']:8.3f} [{lo:.3f}, {hi:.3f}] {c['p_crash_half_width']:6.3f} "
                   f"{c['p_loss_of_control']:7.3f} {c['p_stall']:9.3f}") if c["n"] else \
            f"{'no escape with an outcome':>48s}"
        print(f"{c['strategy']:>{width}s} {h_c:>5s} {'yes' if c['pilot'] else 'no':>6s} {c['n']:5d} "
              f"{numbers} {c['n_no_alarm']:8d} {c['crashes_without_alarm']:5d} {excluded(c):8d}")
    print(f"({summary['estimator']}, {metadata['samples']} samples per case, {metadata['runs']} "
          f"runs; same microbursts and pilots for every case: differences are paired; P(crash) "
          f"counts ground contact and loss of control (LOC, the state left the model's "
          f"envelope); 95 % limits {cases[0]['interval'] if cases else ''}, +- their "
          f"half-width; lost = of the no-alarm runs, aircraft lost all the same (off the "
          f"runway or outside the touchdown limits); excluded = non-finite or untrimmable "
          f"start; results in {out_dir})")
    _report_lost_without_alarm(cases)
    target = metadata.get("target")
    if target:
        verdict = "met" if target["met"] else "NOT met (the sample cap was reached)"
        widest = target["stages"][-1]["widest_half_width"] if target["stages"] else float("nan")
        print(f"precision target +-{target['half_width']:g}: {verdict} after "
              f"{metadata['samples']} samples (checked every {target['step']}, cap "
              f"{target['cap']}); widest half-width {widest:.4f}")
    hard = sum(c["hard_landings"] for c in cases)
    if hard:
        print(f"{hard} approach(es) without alarm reached the runway descending faster than "
              f"1000 ft/min (no flare in the model): outcome 'hard_landing', neither landed nor "
              f"counted as crashes")
    off = sum(c["off_runway_touchdowns"] for c in cases)
    if off:
        print(f"{off} approach(es) without alarm touched down beyond the runway's half-width "
              f"from the centreline (the outflow's drift, no localizer loop): outcome "
              f"'off_runway', neither landed nor counted as crashes")
    aloft = sum(c["n_undecided_without_alarm"] for c in cases)
    if aloft:
        print(f"{aloft} approach(es) without alarm still in the air after every extension: "
              f"outcome 'undecided', neither landed nor counted as crashes")
    undecided = sum(c["n_undecided"] for c in cases)
    if undecided:
        print(f"{undecided} escape(s) still below the start height and descending after every "
              f"extension: outcome 'undecided', in n but not in P(crash)")


def _no_outcome_status(args, cases) -> int:
    """1, with one line on stderr naming them, if any case has no run with an outcome (every
    run failed or could not be trimmed): its P(crash) is no result, not a nan to read on."""
    from windshear.montecarlo.report import cases_without_outcome

    empty = cases_without_outcome(cases)
    if not empty:
        return 0
    named = "; ".join(f"{_case_words(c)}: {c['n_failed']} failed, {c['n_no_trim']} untrimmed"
                      for c in empty[:4])
    more = f"; and {len(empty) - 4} more" if len(empty) > 4 else ""
    print(f"{command_prefix(args)}: error: {len(empty)} of {len(cases)} case(s) have no run "
          f"with an outcome, so no P(crash): {named}{more}", file=sys.stderr)
    return 1


def _case_words(case) -> str:
    h_c = "" if case["h_c_m"] is None else f" {case['h_c_m']:g} m"
    return f"{case['strategy']}{h_c} {'with' if case['pilot'] else 'without'} the pilot"


def _report_lost_without_alarm(cases) -> None:
    """Say, with its limits, how often an aircraft was lost before any alarm."""
    for c in cases:
        if c["crashes_without_alarm"]:
            lo, hi = c["p_crash_without_alarm_ci"]
            h_c = "" if c["h_c_m"] is None else f" h_c {c['h_c_m']:g} m"
            print(f"{c['strategy']}{h_c} {'with' if c['pilot'] else 'without'} the pilot: "
                  f"{c['crashes_without_alarm']} aircraft lost before any alarm, P(crash without "
                  f"alarm) {c['p_crash_without_alarm']:.4f} [{lo:.4f}, {hi:.4f}] over "
                  f"{c['n_flown']} flown runs; P(lost) per encounter "
                  f"{c['p_lost_per_encounter']:.4f}")


def _estimator(metadata) -> str:
    return metadata.get("estimator", "plain Monte Carlo")


def _points(metadata) -> int:
    return metadata.get("sampling", {}).get("points_per_scrambling", 0)


def excluded(case) -> int:
    return case["n_failed"] + case["n_no_trim"]


def _clean(case):
    return {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in case.items()}


def _refuse_uncertain(config) -> None:
    if config.uncertain:
        raise UserError(f"[uncertain] declares {', '.join(config.uncertain)}: factors of "
                        f"'windshear mc sensitivity', which 'mc run' does not sample; remove "
                        f"[uncertain] to run the Monte Carlo study")
    if config.sweep:
        raise UserError(f"[sweep] declares {', '.join(config.sweep)}: axes of 'windshear mc "
                        f"sweep'; remove [sweep] to run one study")
    if config.robustness:
        raise UserError(f"[robustness] declares {', '.join(config.robustness)}: variants of "
                        f"'windshear mc robustness'; remove [robustness] to run one study")
    if config.design:
        raise UserError("[design] is the problem of 'windshear mc design'; remove it to run one "
                        "study")


def sweep_handler(args) -> int:
    from windshear.analyses.sweep import run_sweep

    config = _override(_load(args.config), args)
    if not config.sweep:
        raise UserError(f"{args.config} has no [sweep] section; add e.g. "
                        f"[sweep] escape_pitch_deg = [10, 15, 20]")
    if config.uncertain:
        raise UserError("[uncertain] is for 'mc sensitivity'; remove it to sweep")
    summary = _run_chunked(args, functools.partial(run_sweep, config, args.out),
                           chunks=f"{Path(args.out) / 'variant_*' / 'chunks'}")
    if summary is None:
        return 1
    (figure,) = summary.figures
    if args.json:
        print_json({**summary, "out": str(args.out), "figure": str(figure)})
        return 0
    print(f"{'variant':>24s} {'strategy':>9s} {'h_c':>5s} {'pilot':>6s} {'n':>5s} "
          f"{'P(crash)':>9s} {'vs base [95%]':>24s}")
    for variant in summary["variants"]:
        label = ", ".join(f"{a}={v:g}" for a, v in variant["values"].items())
        for c in variant["cases"]:
            h_c = "-" if c["h_c_m"] is None else f"{c['h_c_m']:g}"
            d = c["vs_base"]
            print(f"{label:>24s} {c['strategy']:>9s} {h_c:>5s} {'yes' if c['pilot'] else 'no':>6s} "
                  f"{c['n']:5d} {c['p_crash']:9.3f} {d['difference']:+8.3f} "
                  f"[{d['ci'][0]:+.3f}, {d['ci'][1]:+.3f}]")
    print(f"(paired over the samples both escaped; variant 0 is the configuration's own "
          f"setting; folders, sweep.json, sweep.csv and {figure.name} in {args.out})")
    return 0


def robustness_handler(args) -> int:
    from windshear.analyses.robustness import run_robustness

    config = _override(_load(args.config), args)
    if not config.robustness:
        raise UserError(f"{args.config} declares no variants; add e.g. "
                        f"[robustness.variants.oseguera_bowles] microburst = "
                        f"{{ model = \"oseguera-bowles\" }}")
    if config.uncertain or config.sweep:
        raise UserError("[uncertain] and [sweep] belong to 'mc sensitivity' and 'mc sweep'; "
                        "remove them to compare models")
    names = args.variants
    if names is not None:
        unknown = [n for n in names if n not in config.robustness]
        if unknown:
            raise UserError(f"--variants {', '.join(unknown)}: not declared; declared: "
                            f"{', '.join(config.robustness)}")
    summary = _run_chunked(args, functools.partial(run_robustness, config, args.out, names=names),
                           chunks=f"{Path(args.out) / '*' / 'chunks'} (base and each variant)")
    if summary is None:
        return 1
    figures = summary.figures
    if args.json:
        print_json({**summary, "out": str(args.out), "figures": [str(f) for f in figures]})
        return 0
    print_robustness_table(summary, figures, args.out)
    return 0


def print_robustness_table(summary: dict, figures: list, out) -> None:
    """The paired differences of every variant, one column a variant, its name in full (issue
    33: names were cut to 16 characters).

    Parameters
    ----------
    summary : dict
        :func:`windshear.analyses.robustness.run_robustness`'s result.
    figures : list of pathlib.Path
        The figures written.
    out : str or pathlib.Path
        The output folder.
    """
    names = [v["variant"] for v in summary["variants"]]
    width = max([16, *map(len, names)])  # a variant's name in full, never cut
    print(f"{'pilot':>6s} {'h_c':>5s} {'pair':>18s} " + " ".join(f"{n:>{width}s}" for n in names))
    for k, row in enumerate(summary["conclusions"]):
        pair = f"{row['strategy_a']}-{row['strategy_b']}"
        cells = []
        for variant in summary["variants"]:
            d = variant["pairs"][k]
            cells.append(f"{d['difference']:+.3f}{'*' if d['verdict'] != 'no difference' else ' '}")
        print(f"{'yes' if row['pilot'] else 'no':>6s} {row['h_c_m']:5g} {pair:>18s} "
              + " ".join(f"{c:>{width}s}" for c in cells))
    if summary["pilot_conclusions"]:
        print(f"\n{'pilot effect':>12s} {'h_c':>5s} {'':>12s} "
              + " ".join(f"{n:>{width}s}" for n in names))
        for k, row in enumerate(summary["pilot_conclusions"]):
            h_c = "-" if row["h_c_m"] is None else f"{row['h_c_m']:g}"
            cells = []
            for variant in summary["variants"]:
                d = variant["pilot_effects"][k]
                cells.append(f"{d['difference']:+.3f}"
                             f"{'*' if d['verdict'] != 'no difference' else ' '}")
            print(f"{row['strategy']:>12s} {h_c:>5s} {'':>12s} "
                  + " ".join(f"{c:>{width}s}" for c in cells))
    print(f"(paired P(crash) differences a - b over the samples both escaped, and with minus "
          f"without the pilot; * the 95 % interval "
          f"excludes 0; verdicts across variants in robustness.json; folders, pairs.csv and "
          f"{', '.join(f.name for f in figures)} in {out})")


def run_handler(args) -> int:
    config = _override(_load(args.config), args)
    _refuse_uncertain(config)
    target = None
    if args.target_ci is not None:
        from windshear.montecarlo.precision import PrecisionTarget

        try:
            target = PrecisionTarget(args.target_ci, args.target_step)
            if config.sampling == "rqmc":
                target.rqmc_first_stage(config.samples, args.chunk, config.points_per_scrambling)
            else:
                target.stages(config.samples, args.chunk)
        except ValueError as error:
            raise UserError(f"--target-ci/--target-step: {error}") from None
    figures = Path(args.out) / "figures" if args.figures else None
    return _execute(config, args, figures_dir=figures, target=target)


def sensitivity_handler(args) -> int:
    from windshear.analyses.sensitivity import run_sensitivity
    from windshear.analyses.sensitivity_design import (
        DEFAULT_BASE_SAMPLES,
        SensitivityDesign,
        study_factors,
    )

    config = config_with_airframe(_load(args.config), args.airframe)
    if args.strategy:
        config = config_with_strategies(config, args.strategy)
    if args.seed is not None:
        config = config.replace(seed=args.seed)
    try:
        design = SensitivityDesign(args.method, args.samples if args.samples is not None
                                   else DEFAULT_BASE_SAMPLES,
                                   study_factors(config), config.seed)
    except ValueError as error:
        raise UserError(f"--samples/--method: {error}") from None
    for warning in design.warnings:  # at once, before hours of runs
        print(f"{command_prefix(args)}: warning: {warning}", file=sys.stderr)
    result = _run_chunked(args, functools.partial(run_sensitivity, config, args.out, design=design))
    if result is None:
        return 1
    (figure,) = result.figures
    if args.json:
        print_json({**result, "out": str(args.out), "figure": str(figure)})
        return 0
    _print_indices(result)
    print(f"(indices.csv, sensitivity.json and {figure.name} in {args.out}; "
          f"{result['runs']} runs; * imprecise: the bootstrap interval is wider than the index, "
          f"or the index is outside [0, 1])")
    for warning in result["warnings"]:
        print(f"warning: {warning}")
    return 0


def _print_indices(result) -> None:
    method = result["design"]["method"]
    measure = {"sobol": "ST", "delta": "delta", "pawn": "pawn"}[method]
    names = list(result["factor_groups"])
    print(f"h_min: {measure}; crash: PAWN (median KS). Columns: {', '.join(names)}")
    for case in result["cases"]:
        h_c = "-" if case["h_c_m"] is None else f"{case['h_c_m']:g}"
        label = f"{case['strategy']:>9s} {h_c:>5s} {'pilot' if case['pilot'] else 'alone':>6s}"
        for response, key in (("h_min", measure), ("crash", "pawn")):
            values = [case[response].get(n, {}).get(key, (None,))[0] for n in names]
            marked = set(case[response].get("imprecise", ()))
            shown = " ".join("   -   " if v is None else
                             f"{v:6.3f}{'*' if f'{n} {key}' in marked else ' '}"
                             for n, v in zip(names, values))
            print(f"{label} {response:>6s} {shown}")


def paper_handler(args) -> int:
    from windshear.study.config import paper_study

    config = _load(args.config) if args.config else paper_study()
    config = _override(config, args)
    _refuse_uncertain(config)
    return _execute(config, args, figures_dir=Path(args.out) / "figures")


def report_handler(args) -> int:
    from windshear.montecarlo.figures import write_study_figures
    from windshear.montecarlo.report import streamed_case_summaries

    folder = Path(args.dir)
    if not (folder / "samples.csv").exists() or not (folder / "metadata.json").exists():
        from windshear.study.plan import PLAN_FILE

        if (folder / "chunks" / PLAN_FILE).exists():
            raise UserError(f"the study in {folder} is not finished (interrupted, or some chunks "
                            f"failed): run the same 'windshear mc run ... --out {folder}' again "
                            f"with --resume")
        raise UserError(f"{folder} has no samples.csv and metadata.json; run 'windshear mc run'")
    from windshear.study.table_records import verified_study

    metadata = verified_study(folder, ("samples.csv",))
    cases = streamed_case_summaries(folder / "samples.csv", points_per_scrambling=_points(metadata))
    if args.figures:
        written = write_study_figures(folder / "samples.csv", args.figures, cases)
        print(f"{command_prefix(args)}: wrote {len(written)} figures in {args.figures}: "
              f"{', '.join(Path(f).name for f in written)}", file=sys.stderr)
    if args.html:
        from windshear.montecarlo.html_report import study_html
        from windshear.study.files import atomic_write_text

        atomic_write_text(Path(args.html), study_html(folder / "samples.csv", cases, metadata))
        print(f"{command_prefix(args)}: wrote {args.html}", file=sys.stderr)
    _emit(cases, metadata, args.json, folder)
    return _no_outcome_status(args, cases)


def design_handler(args) -> int:
    from windshear.analyses.design import run_design

    config = _load(args.config)
    if not config.design:
        raise UserError(f"{args.config} has no [design] section; see examples/design.toml")
    config = _override(config, args, designing=True)
    if args.budget is not None:
        config = config.replace(design={**config.design, "budget": args.budget})
    if args.validation_seed is not None:
        config = config.replace(design={**config.design, "validation_seed": args.validation_seed})
    if args.regret is not None and not (Path(args.regret) / "regret.csv").is_file():
        raise UserError(f"--regret {args.regret}: no regret.csv there; run windshear optimal "
                        "regret --out FOLDER first")
    result = _run_chunked(args, functools.partial(run_design, config, args.out,
                                                  regret_folder=args.regret),
                          chunks=f"{Path(args.out) / 'candidates'}")
    if result is None:
        return 1
    if args.json:
        print_json(result)
        return 0
    values = ", ".join(f"{k} = {v:.3g}" for k, v in result["design"].items())
    print(f"design: {values}")
    for block in ("in_sample", "out_of_sample"):
        d = result[block]["design"]
        print(f"{block.replace('_', ' ')} (seed {result[block]['seed']}, n = {d['n']}): "
              f"{result['problem']['objective']} = {d['p']:.3f} [{d['ci'][0]:.3f}, {d['ci'][1]:.3f}]")
    print(f"optimism of selection (in - out of sample): {result['optimism']:+.3f}")
    for name, paired in result["out_of_sample"]["vs"].items():
        print(f"  out of sample, design - {name}: {paired['difference']:+.3f} "
              f"[{paired['ci'][0]:+.3f}, {paired['ci'][1]:+.3f}] (n = {paired['n']})")
    return 0

