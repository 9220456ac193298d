"""``windshear version``: the version, the commit and the model fingerprint of this windshear."""

from __future__ import annotations

from windshear.cli.common import print_json, set_handler

__all__ = ["register", "run"]


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "version", help="the version, git commit and model fingerprint",
        description="Print windshear's version, the git commit it runs from (null outside a "
                    "checkout; '+dirty' when the package's files have uncommitted changes) and "
                    "the model fingerprint: a hash of everything that decides a run's numbers "
                    "(windshear.study.fingerprint). Every stored result records all three; a "
                    "result whose fingerprint differs from this one came from another model.")
    parser.add_argument("--parts", action="store_true",
                        help="also give the hash of each part of the fingerprint")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    set_handler(parser, run)


def run(args) -> int:
    from windshear.study.fingerprint import fingerprint_parts, version_record

    record = version_record()
    if args.parts:
        record["fingerprint_parts"] = fingerprint_parts()
    if args.json:
        print_json(record)
        return 0
    print(f"windshear {record['version']}")
    print(f"git commit         {record['git_commit'] or 'none (not a git checkout)'}")
    print(f"model fingerprint  {record['model_fingerprint']}")
    for name, digest in record.get("fingerprint_parts", {}).items():
        print(f"  {name:<17s}{digest}")
    return 0
