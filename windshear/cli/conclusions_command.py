"""``windshear mc conclusions``: the paper's conclusions as hypotheses, on several study folders."""

from __future__ import annotations

import sys
from pathlib import Path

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

__all__ = ["RESULT_FILE", "register", "conclusions_handler"]

RESULT_FILE = "conclusions.json"
"""What ``mc conclusions --out DIR`` writes into DIR."""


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
    add_out_folder(parser, RESULT_FILE)
    add_quiet_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    set_handler(parser, conclusions_handler)


def _frames(dirs) -> dict:
    from windshear.montecarlo import load_study_frame

    frames, resolved = {}, {}
    for text in dirs:
        folder = Path(text)
        if not (folder / "metadata.json").exists():
            raise UserError(f"{folder} is not a finished study folder (no metadata.json); run "
                            f"'windshear mc run CONFIG --out {folder}'")
        real = folder.resolve()
        if real in resolved:
            raise UserError(f"{resolved[real]} and {folder} are the same folder; give each seed's "
                            f"folder once")
        resolved[real] = folder
        if folder.name in frames:
            raise UserError(f"two study folders are named {folder.name}; give distinct names")
        frames[folder.name] = load_study_frame(folder)
    return frames


def _fig11(frames: dict, args) -> dict:
    """Fig. 11's counts per folder, each flown with its folder's model on its noise seeds, one
    task per folder (in this process, or on Dask workers with --workers or --scheduler)."""
    from windshear.analyses.fig11 import Fig11Task, fly_fig11_task

    threads = args.threads or (2 if args.workers is None and args.scheduler is None else 1)
    tasks = [Fig11Task(name, frame.attrs["windshear"]["configuration"],
                       frame.attrs["windshear"]["seed"], args.fig11_seeds, args.backend,
                       threads) for name, frame in frames.items()]
    if not args.quiet:
        print(f"Fig. 11: {len(tasks)} folders x 3 encounters x {args.fig11_seeds} noise seeds x 2",
              file=sys.stderr, flush=True)
    executor = executor_from(args)
    result, failures = {}, []
    try:
        for task, counts, error in executor.run(fly_fig11_task, tasks):
            if error is not None:
                failures.append(f"{task.name}: {error.strip().splitlines()[-1]}")
            result[task.name] = counts
    finally:
        executor.close()
    if failures:
        raise UserError(f"Fig. 11 could not be flown for {'; '.join(failures)}")
    return {name: result[name] for name in frames}


def conclusions_handler(args) -> int:
    from windshear.analyses.conclusion_report import check_folders, text_report

    if not 0.5 <= args.confidence < 1.0:
        raise UserError(f"--confidence = {args.confidence:g} is out of range; allowed [0.5, 1)")
    if not 0.0 < args.margin < 0.5:
        raise UserError(f"--margin = {args.margin:g} is out of range; allowed (0, 0.5)")
    from windshear.analyses.pooling import PoolingError, check_poolable

    frames = _frames(args.dirs)
    try:
        # before Fig. 11 is flown: folders that cannot be pooled are refused at once
        check_poolable({name: frame.attrs.get("windshear", {}) for name, frame in frames.items()})
    except PoolingError as error:
        raise UserError(str(error)) from None
    if args.out:
        from windshear.study.owned_files import claim_role, refuse_foreign

        refuse_foreign([Path(args.out) / RESULT_FILE])
        claim_role(args.out, "conclusions")
    fig11 = _fig11(frames, args) if args.fig11_seeds else None
    result = check_folders(frames, args.confidence, args.margin, fig11)
    if args.out:
        from windshear.study.owned_files import write_owned_json

        write_owned_json(Path(args.out) / RESULT_FILE, result)
    if args.json:
        print_json(result)
    else:
        print(text_report(result, args.detail))
    return 0
