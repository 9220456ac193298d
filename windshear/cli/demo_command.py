"""``windshear demo``: the paper's study at a small sample size, so a newcomer sees figures in
minutes (``make demo``)."""

from __future__ import annotations

from pathlib import Path

from windshear.cli.common import (
    add_airframe_argument,
    add_out_folder,
    add_quiet_argument,
    add_threads_argument,
    config_with_airframe,
    integer_in,
    print_json,
    set_handler,
)

__all__ = ["register", "run", "demo_table"]


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "demo", help="a quick look: Figs. 4 and 11 and a small paper study",
        description="Draw Figs. 4 and 11, then run the paper's study with few samples per case "
                    "and draw its figures (Figs. 5-10, 12). Results in --out.")
    add_out_folder(parser, "the figures and the study", default="demo-output")
    parser.add_argument("--samples", type=integer_in(1, 100_000), default=40, metavar="N",
                        help="samples per case, 1 to 100000 (default 40; the paper used about "
                             "500)")
    add_threads_argument(parser)
    add_quiet_argument(parser)
    add_airframe_argument(parser)
    parser.add_argument("--json", action="store_true",
                        help="print the files written and every case's summary as JSON")
    set_handler(parser, run)


def run(args) -> int:
    from windshear.guidance.figures import figure_4, figure_11
    from windshear.montecarlo.figures import FIGURE_NAMES, write_figures
    from windshear.montecarlo.report import aero_data_limit_deg, case_summaries
    from windshear.montecarlo.study import load_study, run_study
    from windshear.study.config import paper_study
    from windshear.study.owned_files import claim_role, record_written, refuse_foreign

    out = Path(args.out)
    # the names `windshear figure 4|11` writes
    figures = [out / "fig4.png", out / "fig11.png"]
    # every name the demo writes is checked before the first is drawn: a user's file is never
    # replaced, not even one that comes before the file that is refused
    refuse_foreign([*figures, *(out / "figures" / name for name in FIGURE_NAMES)])
    claim_role(out, "demo")
    config = config_with_airframe(paper_study(), args.airframe).replace(samples=args.samples)
    for draw, path in zip((figure_4, figure_11), figures):
        draw(path, airframe=config.airframe)  # the airframe the study flies
        record_written(path)
    # rerunning the demo reuses its finished study (the plan check refuses other settings)
    run_study(config, out / "study", threads=args.threads,
              chunk_size=min(args.samples, 100), resume=True, progress=not args.quiet)
    table, _ = load_study(out / "study")
    written = write_figures(table, out / "figures")
    cases = case_summaries(table, beyond_aero_data_deg=aero_data_limit_deg(config.airframe))
    if args.json:
        print_json({"figures": [str(f) for f in figures] + [str(f) for f in written],
                    "samples_csv": str(out / "study" / "samples.csv"), "cases": cases})
        return 0
    print(f"wrote {figures[0]} and {figures[1]}")
    print(demo_table(cases, args.samples))
    print(f"figures: {out / 'figures'} ({len(written)} files); per-run table: "
          f"{out / 'study' / 'samples.csv'}")
    return 0


def demo_table(cases: list[dict], samples: int) -> str:
    """The demo's table: P(crash) over the escapes with its 95 % Clopper-Pearson limits, and n
    with the samples that did not count (no alarm, failed, untrimmed)."""
    lines = [f"{'strategy':>9s} {'h_c':>5s} {'pilot':>6s} {'n':>4s} {'P(crash)':>9s} "
             f"{'95 % limits':>15s}  not escapes (of {samples} samples)"]
    for c in cases:
        h_c = "-" if c["h_c_m"] is None else f"{c['h_c_m']:g}"
        low, high = c["p_crash_ci"]
        left = ", ".join(f"{count} {what}" for count, what in (
            (c["n_no_alarm"], "no alarm"), (c["n_failed"], "failed"),
            (c["n_no_trim"], "untrimmed")) if count) or "-"
        lines.append(f"{c['strategy']:>9s} {h_c:>5s} {'yes' if c['pilot'] else 'no':>6s} "
                     f"{c['n']:4d} {c['p_crash']:9.3f} [{low:5.3f}, {high:5.3f}]  {left}")
    return "\n".join(lines)
