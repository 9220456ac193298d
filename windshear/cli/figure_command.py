"""``windshear figure N``: the paper's single-encounter figures."""

from __future__ import annotations

from windshear.cli.common import UserError, output_file, print_json


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "figure", help="draw the paper's Fig. 4 or Fig. 11",
        description="Fig. 4: altitude histories of the three strategies (f_r = f_h = 2, "
                    "h_c = 40 m). Fig. 11: altitude guidance at h_c = 50 m in three encounters, "
                    "with and without the pilot at its mean parameters.")
    parser.add_argument("number", type=int, choices=(4, 11), help="figure number")
    parser.add_argument("--out", type=output_file, required=True, metavar="FILE",
                        help="image file (png, pdf, svg)")
    parser.add_argument("--json", action="store_true", help="print the runs' summaries as JSON")
    parser.set_defaults(handler=run)


def run(args) -> int:
    from windshear.guidance.figures import figure_4, figure_11

    if not str(args.out).lower().endswith((".png", ".pdf", ".svg")):
        raise UserError(f"--out {args.out!r} must end in .png, .pdf or .svg")
    results = figure_4(args.out) if args.number == 4 else figure_11(args.out)
    summaries = {("/".join(str(k) for k in key) if isinstance(key, tuple) else key):
                 {k: v for k, v in r.summary.items() if k != "end_state"}
                 for key, r in results.items()}
    if args.json:
        print_json({"figure": args.number, "file": args.out, "runs": summaries})
    else:
        print(f"wrote {args.out}")
    return 0
