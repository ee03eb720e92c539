"""A run's folder, case by case (issue 22): another run writing into it, a stop signal, an
earlier run's checkpoint left in it. Each case sets up its folder, runs onion and checks the
exit code, the one line on stderr and what the folder holds afterwards.

usage: run_folder.py --onion ONION --out DIR
"""
import json
import os
import signal
import subprocess
import sys
import time

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from case_runner import run_cases  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tests", "determinism"))
from check import compare_runs  # noqa: E402
POLYTROPE = os.path.join(ROOT, "examples", "polytrope.toml")
# Long enough to be still running when the case acts on it (about a minute; every case kills
# it or stops it within a second or two).
LONG = ["--set", "run.t_end=1000", "--set", "polytrope.relax_time=0"]
# Short runs: a fraction of a second.
SHORT = ["--set", "polytrope.relax_time=0", "--set", "initial.n_shells=100"]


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
    code, lines, _ = onion_run(onion, ["run", POLYTROPE, "--out", out, "--quiet", *SHORT,
                                       "--set", "run.t_end=0.1"])
    return "" if code == 0 else f"a run after the first was killed: exit {code}, {lines!r}"


def read_summary(out):
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def interrupted(onion, out, sig, *extra):
    """A long run stopped by `sig` once under way: '' if it ends as an interrupted run should
    (exit 128 + sig, one line naming the signal, summary.json "interrupted", run.h5 with its
    last snapshot at the summary's time), else why not."""
    run = start_long_run(onion, out, *extra)
    time.sleep(0.3)
    run.send_signal(sig)
    _, stderr = run.communicate(timeout=30)
    lines = stderr.strip().splitlines()
    name = signal.Signals(sig).name
    if run.returncode != 128 + sig or len(lines) != 1 or f"interrupted by {name}" not in lines[0]:
        return f"exit {run.returncode}, stderr {lines!r}"
    summary = read_summary(out)
    with h5py.File(os.path.join(out, "run.h5"), "r") as f:
        last = f["snapshots"][sorted(f["snapshots"])[-1]].attrs["t"]
        rows = len(f["history"]["t"][()])
    if summary["status"] != "interrupted" or last != summary["t"] or rows == 0:
        return f"summary {summary['status']} at t = {summary['t']}, last snapshot t = {last}"
    return ""


def sigterm_then_restart(onion, out):
    """SIGTERM, then --restart: the run ends bit-identical to one never interrupted."""
    whole = out + "-whole"
    # Long enough (about 1.5 s) to be under way when the signal comes 0.3 s after it starts.
    sets = ["--set", "run.t_end=600", *SHORT]
    why = interrupted(onion, out, signal.SIGTERM, *sets)
    if why:
        return why
    code, lines, _ = onion_run(onion, ["run", "--restart", out, "--quiet"])
    if code != 0:
        return f"restart: exit {code}, {lines!r}"
    code, lines, _ = onion_run(onion, ["run", POLYTROPE, "--out", whole, "--quiet", *LONG, *sets])
    differences = compare_runs(whole, out) if code == 0 else [f"exit {code}, {lines!r}"]
    return "; ".join(differences[:5])


def sigint(onion, out):
    return interrupted(onion, out, signal.SIGINT)


def sighup(onion, out):
    return interrupted(onion, out, signal.SIGHUP)


def sigterm_during_setup(onion, out):
    """A SIGTERM before the run steps (here in a polytrope's endless relaxation) ends it at once,
    as nothing is written yet to end cleanly."""
    run = subprocess.Popen([onion, "run", POLYTROPE, "--out", out, "--quiet",
                            "--set", "polytrope.relax_time=1e9"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    time.sleep(0.5)
    run.send_signal(signal.SIGTERM)
    try:
        run.wait(timeout=10)
    except subprocess.TimeoutExpired:
        run.kill()
        run.wait()
        return "still running 10 s after SIGTERM"
    return "" if run.returncode == -signal.SIGTERM else f"exit {run.returncode}"


def stale_checkpoint_removed(onion, out):
    """A new run in a folder holding an earlier run's checkpoint removes it, so that --restart
    cannot continue the earlier run into the new one's outputs."""
    code, lines, _ = onion_run(onion, ["run", POLYTROPE, "--out", out, "--quiet", *SHORT,
                                       "--set", "run.t_end=1", "--set",
                                       "output.checkpoint_every_steps=100"])
    if code != 0 or not os.path.exists(os.path.join(out, "checkpoint.h5")):
        return f"the first run: exit {code}, {lines!r}, checkpoint.h5 written: " + \
            str(os.path.exists(os.path.join(out, "checkpoint.h5")))
    code, lines, _ = onion_run(onion, ["run", POLYTROPE, "--out", out, "--quiet", *SHORT,
                                       "--set", "run.t_end=0.5", "--set", "output.checkpoint_every=0"])
    if code != 0:
        return f"the second run: exit {code}, {lines!r}"
    return refused(*onion_run(onion, ["run", "--restart", out, "--quiet"]), "no such checkpoint file")


CASES = [second_run_refused, sigterm_then_restart, sigint, sighup, sigterm_during_setup,
         stale_checkpoint_removed]


def main():
    run_cases(CASES, lambda args: args.onion)


if __name__ == "__main__":
    main()
