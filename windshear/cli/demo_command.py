"""``windshear demo``: the paper's study at a small sample size, so a newcomer sees figures in
minutes (``make demo``)."""

from __future__ import annotations

from pathlib import Path

from windshear.cli.common import THREADS, integer_in, output_dir


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "demo", help="a quick look: Figs. 4 and 11 and a small paper study",
        description="Draw Figs. 4 and 11, then run the paper's study with few samples per case "
                    "and draw its figures (Figs. 5-10, 12). Results in --out.")
    parser.add_argument("--out", type=output_dir, default="demo-output", metavar="DIR")
    parser.add_argument("--samples", type=integer_in(1, 100_000), default=40, metavar="N",
                        help="samples per case (default 40; the paper used about 500)")
    parser.add_argument("--threads", type=THREADS, default=2, metavar="K")
    parser.set_defaults(handler=run)


def run(args) -> int:
    from windshear.guidance.figures import figure_4, figure_11
    from windshear.montecarlo.figures import write_figures
    from windshear.montecarlo.report import case_summaries
    from windshear.montecarlo.study import load_study, run_study
    from windshear.study.config import config_from_dict

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    figure_4(out / "fig04_altitude_histories.png")
    figure_11(out / "fig11_altitude_guidance_pilot.png")
    print(f"wrote {out / 'fig04_altitude_histories.png'} and {out / 'fig11_altitude_guidance_pilot.png'}")
    config = config_from_dict({"study": {"samples": args.samples}})
    # rerunning the demo reuses its finished study (the plan check refuses other settings)
    run_study(config, out / "study", threads=args.threads, chunk_size=min(args.samples, 100),
              resume=True)
    table, _ = load_study(out / "study")
    written = write_figures(table, out / "figures")
    print(f"{'strategy':>9s} {'h_c':>5s} {'pilot':>6s} {'n':>4s} {'P(crash)':>9s}")
    for c in case_summaries(table):
        h_c = "-" if c["h_c_m"] is None else f"{c['h_c_m']:g}"
        print(f"{c['strategy']:>9s} {h_c:>5s} {'yes' if c['pilot'] else 'no':>6s} {c['n']:4d} "
              f"{c['p_crash']:9.3f}")
    print(f"figures: {out / 'figures'} ({len(written)} files); per-run table: "
          f"{out / 'study' / 'samples.csv'}")
    return 0
