"""``windshear mc conclusions``: the paper's conclusions as hypotheses, on several study folders."""

from __future__ import annotations

from windshear.cli.common import (
    UserError,
    add_backend_argument,
    add_executor_arguments,
    add_out_folder,
    add_quiet_argument,
    add_threads_argument,
    executor_from,
    integer_in,
    print_json,
    set_handler,
)

__all__ = ["register", "conclusions_handler"]


def register(sub) -> None:
    parser = sub.add_parser(
        "conclusions", help="check the paper's conclusions (a)-(f), Fig. 6 and Fig. 11 on "
                            "study folders",
        description="Test each of the paper's conclusions (a)-(f), Fig. 6's four values and "
                    "Fig. 11's outcomes on the runs of every study folder pooled (paired Tango "
                    "intervals and exact McNemar tests on the pooled pairs, simultaneous over "
                    "each part's commanded altitudes by Bonferroni): the verdict (reproduced / "
                    "partly / not reproduced, or not decided where too few runs test nothing) comes "
                    "from the pooled evidence, 'stable' means no "
                    "significant heterogeneity between the seeds (Cochran's Q, "
                    "windshear.montecarlo.heterogeneity), and each seed's own verdict is given "
                    "as detail. The folders must be independent seeds of one study: the same "
                    "configuration and model, each seed once. windshear.analyses.conclusions "
                    "states every hypothesis.")
    parser.add_argument("dirs", metavar="DIR", nargs="+",
                        help="finished study folders, one per independent seed of one study")
    parser.add_argument("--confidence", type=float, default=0.95, metavar="C",
                        help="family-wise level of each part, [0.5, 1) (default 0.95)")
    parser.add_argument("--margin", type=float, default=0.05, metavar="M",
                        help="equivalence margin of 'insensitive' and 'statistically the same', "
                             "a difference of probabilities in (0, 0.5) (default 0.05)")
    parser.add_argument("--fig11-noise-count", "--fig11-seeds", type=integer_in(0, 10_000),
                        default=20, metavar="N", dest="fig11_seeds",
                        help="how many noise seeds per Fig. 11 encounter, 0 to 10000, flown with "
                             "each folder's model (default 20; 0 skips Fig. 11; --fig11-seeds is "
                             "its old name)")
    parser.add_argument("--detail", action="store_true", help="print every part and cell")
    add_threads_argument(parser, default=None, where="default 2 in-process, 1 per Dask worker")
    add_backend_argument(parser)
    add_executor_arguments(parser, "folders' Fig. 11 flights")
    add_out_folder(parser, "conclusions.json and conclusions.md")
    add_quiet_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    set_handler(parser, conclusions_handler)


def conclusions_handler(args) -> int:
    from windshear.analyses.conclusion_report import text_report
    from windshear.analyses.conclusions_study import Fig11Error, run_conclusions
    from windshear.analyses.pooling import PoolingError
    from windshear.study.run_options import RunOptions

    if not 0.5 <= args.confidence < 1.0:
        raise UserError(f"--confidence = {args.confidence:g} is out of range; allowed [0.5, 1)")
    if not 0.0 < args.margin < 0.5:
        raise UserError(f"--margin = {args.margin:g} is out of range; allowed (0, 0.5)")
    executor = executor_from(args)
    options = RunOptions(threads=args.threads, backend=args.backend, progress=not args.quiet,
                         executor=executor)
    try:
        result = run_conclusions(args.dirs, args.out, options=options,
                                 confidence=args.confidence, margin=args.margin,
                                 fig11_noise_count=args.fig11_seeds)
    except (PoolingError, Fig11Error) as error:
        raise UserError(str(error)) from None
    finally:
        executor.close()
    if args.json:
        print_json(result)
    else:
        print(text_report(result, args.detail))
    return 0
