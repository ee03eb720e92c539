"""A run's folder, case by case (issue 22): what `onion run` does with a folder that another
run is writing into. Each case sets up its folder, runs onion and checks the exit code, the one
line on stderr and what the folder holds afterwards.

usage: run_folder.py --onion ONION --out DIR
"""
import argparse
import os
import shutil
import signal
import subprocess
import sys
import time

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
POLYTROPE = os.path.join(ROOT, "examples", "polytrope.toml")
# Long enough to be still running when the case acts on it (about a minute; every case kills
# it or stops it within a second or two).
LONG = ["--set", "run.t_end=1000", "--set", "polytrope.relax_time=0"]


def onion_run(onion, argv, timeout=60):
    p = subprocess.run([onion, *argv], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stderr.strip().splitlines(), p.stdout


def start_long_run(onion, out, *extra):
    proc = subprocess.Popen([onion, "run", POLYTROPE, "--out", out, "--quiet", *LONG, *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # run.h5 is written once the run holds its folder and has begun.
    deadline = time.time() + 30
    while not os.path.exists(os.path.join(out, "run.h5")):
        if proc.poll() is not None or time.time() > deadline:
            raise RuntimeError(f"the long run did not start: {proc.communicate()}")
        time.sleep(0.02)
    return proc


def refused(code, lines, stdout, text):
    """Exit 2, one line on stderr containing `text`, nothing on stdout: '' if so, else why not."""
    if code == 2 and len(lines) == 1 and text in lines[0] and not stdout:
        return ""
    return f"exit {code}, stderr {lines!r}, stdout {stdout!r}"


def second_run_refused(onion, out):
    """Two runs into one folder: the second is refused, as is a restart in it, and the first
    keeps running; once it is gone the folder takes a run again."""
    first = start_long_run(onion, out)
    try:
        text = f"{out}: another onion run is running in this folder"
        why = refused(*onion_run(onion, ["run", POLYTROPE, "--out", out, "--quiet"]), text)
        why = why or refused(*onion_run(onion, ["run", "--restart", out, "--quiet"]), text)
        if not why and first.poll() is not None:
            why = "the first run ended"
    finally:
        first.send_signal(signal.SIGKILL)
        first.wait()
    if why:
        return why
    code, lines, _ = onion_run(onion, ["run", POLYTROPE, "--out", out, "--quiet",
                                       "--set", "run.t_end=0.1"])
    return "" if code == 0 else f"a run after the first was killed: exit {code}, {lines!r}"


CASES = [second_run_refused]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--onion", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    shutil.rmtree(args.out, ignore_errors=True)
    os.makedirs(args.out)
    failed = 0
    for case in CASES:
        why = case(args.onion, os.path.join(args.out, case.__name__))
        print(("ok   " if not why else "FAIL ") + case.__name__ + (f": {why}" if why else ""))
        failed += bool(why)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
