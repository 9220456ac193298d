"""``windshear figure N``: the paper's single-encounter figures."""

from __future__ import annotations

from pathlib import Path

from windshear.cli.common import (
    add_airframe_argument,
    add_out_folder,
    airframe_from,
    print_json,
    set_handler,
)

__all__ = ["FORMATS", "register", "run"]

FORMATS = ("png", "pdf", "svg")


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "figure", help="draw the paper's Fig. 4 or Fig. 11",
        description="Fig. 4: altitude histories of the three strategies (f_r = f_h = 2, "
                    "h_c = 40 m). Fig. 11: altitude guidance at h_c = 50 m in three encounters, "
                    "with and without the pilot at its mean parameters.")
    parser.add_argument("number", type=int, choices=(4, 11), help="figure number")
    add_out_folder(parser, "figNUMBER.FORMAT", required=True)
    parser.add_argument("--format", choices=FORMATS, default="png",
                        help="png, pdf or svg (default png)")
    add_airframe_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the runs' summaries as JSON")
    set_handler(parser, run)


def run(args) -> int:
    from windshear.guidance.figures import figure_4, figure_11
    from windshear.study.owned_files import refuse_foreign

    path = Path(args.out) / f"fig{args.number}.{args.format}"
    refuse_foreign([path])
    path.parent.mkdir(parents=True, exist_ok=True)
    airframe = airframe_from(args)
    results = figure_4(path, airframe=airframe) if args.number == 4 \
        else figure_11(path, airframe=airframe)
    summaries = {("/".join(str(k) for k in key) if isinstance(key, tuple) else key):
                 {k: v for k, v in r.summary.items() if k != "end_state"}
                 for key, r in results.items()}
    if args.json:
        print_json({"figure": args.number, "file": str(path), "runs": summaries})
    else:
        print(f"wrote {path}")
    return 0
