"""The main of the case-by-case CLI tests: --onion ONION --out DIR, a scratch folder per case,
one line per case (ok, or FAIL with why), exit 1 if any failed."""
import argparse
import os
import shutil
import sys


def fresh_arguments(extra=None):
    """--onion ONION --out DIR from the command line (and what `extra(parser)` adds), DIR
    emptied: what every script of the CLI and sweep tests starts from."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--onion", required=True)
    ap.add_argument("--out", required=True)
    if extra:
        extra(ap)
    args = ap.parse_args()
    shutil.rmtree(args.out, ignore_errors=True)
    os.makedirs(args.out)
    return args


def run_cases(cases, argument=lambda args: args):
    """Calls case(argument(args), DIR/<case name>) for each case; '' means it passed."""
    args = fresh_arguments()
    failed = 0
    for case in cases:
        why = case(argument(args), os.path.join(args.out, case.__name__))
        print(("ok   " if not why else "FAIL ") + case.__name__ + (f": {why}" if why else ""))
        failed += bool(why)
    sys.exit(1 if failed else 0)
