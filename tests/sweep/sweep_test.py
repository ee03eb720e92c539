"""onion sweep: the results do not depend on how many runs go at once, nor on a kill.

The same grid (examples/polytrope.toml, 4 amplitudes x 2 shell numbers) is swept
(a) one run at a time, (b) three at a time, and (c) two at a time, killed with SIGKILL (the
whole process group, as a batch system or the OOM killer would) once a few runs have
finished, then resumed, and (d) two at a time, stopped by SIGTERM, then resumed. The four
results.csv must be identical apart from wall_seconds and origin (the bookkeeping of what was
kept), every run folder bit-identical (run.h5 and summary.json, tests/determinism/check.py),
and the resumed sweep must have kept the runs that had finished, continued those interrupted
and run the others; (e) a finished run whose run.h5 is then truncated is run again.
usage: sweep_test.py --onion ONION --out DIR
"""
import csv
import json
import os
import signal
import subprocess
import sys
import time

import h5py

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.join(here, "..", "..")
sys.path.insert(0, os.path.join(here, "..", "determinism"))
sys.path.insert(0, os.path.join(here, "..", "cli"))
from case_runner import fresh_arguments  # noqa: E402
from check import compare_runs  # noqa: E402

# Each run takes about a second; checkpoints every 2000 steps (some 12 to 24 a run) give the
# runs cut short by the kill a checkpoint to continue from.
T_END = 50.0
SWEEP = """[sweep]
input = "{input}"

[sweep.set]
"run.t_end" = 50.0
"polytrope.relax_time" = 10.0
"output.checkpoint_every_steps" = 2000

[sweep.vary]
"polytrope.amplitude" = {{ from = 0.01, to = 0.04, step = 0.01 }}
"initial.n_shells" = [100, 200]
"""
RUNS = 8
BOOKKEEPING = ("wall_seconds", "origin")


def read_rows(out):
    with open(os.path.join(out, "results.csv"), newline="") as f:
        return list(csv.DictReader(f))


def comparable(rows):
    return [{k: v for k, v in row.items() if k not in BOOKKEEPING} for row in rows]


def sweep(onion, sweep_file, out, jobs, **popen):
    return subprocess.Popen([onion, "sweep", sweep_file, "--out", out, "--jobs", str(jobs), "--quiet"],
                            **popen)


def finished(out):
    try:
        return sum(row["status"] == "ok" for row in read_rows(out))
    except (OSError, KeyError):
        return 0


def checkpoint_time(folder):
    try:
        with h5py.File(os.path.join(folder, "checkpoint.h5"), "r") as f:
            return float(f["scalars"]["t"][0])
    except (OSError, KeyError):
        return None


def stepping(out):
    """Whether a run of the sweep is past its set-up and far from its end (a checkpoint before
    0.8 t_end, no summary yet): only then does a stop signal surely end it with an
    "interrupted" summary, not find it writing its last outputs."""
    runs = os.path.join(out, "runs")
    if not os.path.isdir(runs):
        return False
    for name in os.listdir(runs):
        folder = os.path.join(runs, name)
        t = checkpoint_time(folder)
        if t is not None and t < 0.8 * T_END and not os.path.exists(os.path.join(folder, "summary.json")):
            return True
    return False


def main():
    args = fresh_arguments()
    sweep_file = os.path.join(args.out, "grid.toml")
    with open(sweep_file, "w") as f:
        f.write(SWEEP.format(input=os.path.abspath(os.path.join(root, "examples", "polytrope.toml"))))
    outs = {k: os.path.join(args.out, k) for k in ("a", "b", "c", "d")}
    failures = []

    for name, jobs in (("a", 1), ("b", 3)):
        start = time.time()
        code = sweep(args.onion, sweep_file, outs[name], jobs).wait()
        print(f"({name}) jobs = {jobs}: exit {code} in {time.time() - start:.1f} s")
        if code != 0:
            failures.append(f"({name}) exit code {code}")

    # (c): its own session, so that killpg takes the sweep and its runs at once.
    start = time.time()
    proc = sweep(args.onion, sweep_file, outs["c"], 2, start_new_session=True)
    while proc.poll() is None and finished(outs["c"]) < 3:
        time.sleep(0.02)
    time.sleep(0.2)  # the runs under way get past a checkpoint
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    # What the resumed sweep should keep: every run whose summary says ok, including one that
    # finished after the sweep last wrote results.csv.
    before = 0
    for name in os.listdir(os.path.join(outs["c"], "runs")):
        try:
            with open(os.path.join(outs["c"], "runs", name, "summary.json")) as f:
                before += json.load(f)["status"] == "ok"
        except OSError:
            pass
    print(f"(c) jobs = 2: killed after {time.time() - start:.1f} s with {before} of {RUNS} runs finished")
    if before >= RUNS:
        failures.append("(c) the sweep finished before it could be killed")
    code = sweep(args.onion, sweep_file, outs["c"], 2).wait()
    origins = [row["origin"] for row in read_rows(outs["c"])]
    print(f"(c) resumed: exit {code}; " + ", ".join(f"{origins.count(o)} {o}" for o in ("kept", "restarted", "ran")))
    if code != 0:
        failures.append(f"(c) resumed: exit code {code}")
    if origins.count("kept") != before:
        failures.append(f"(c) resumed: {origins.count('kept')} runs kept, {before} had finished")

    # (d): SIGTERM to the sweep alone: it stops its runs, each of which ends its step and
    # writes its summary ("interrupted") and a checkpoint; the resumed sweep continues them.
    proc = sweep(args.onion, sweep_file, outs["d"], 2)
    while proc.poll() is None and (finished(outs["d"]) < 2 or not stepping(outs["d"])):
        time.sleep(0.02)
    proc.send_signal(signal.SIGTERM)
    code = proc.wait()
    statuses = []
    for name in os.listdir(os.path.join(outs["d"], "runs")):
        try:
            with open(os.path.join(outs["d"], "runs", name, "summary.json")) as f:
                statuses.append(json.load(f)["status"])
        except OSError:
            pass
    print(f"(d) jobs = 2: SIGTERM -> exit {code}; runs: " +
          ", ".join(f"{statuses.count(s)} {s}" for s in ("ok", "interrupted")))
    if code != 143 or statuses.count("interrupted") == 0:
        failures.append(f"(d) SIGTERM: exit code {code}, {statuses.count('interrupted')} runs interrupted")
    code = sweep(args.onion, sweep_file, outs["d"], 2).wait()
    origins = [row["origin"] for row in read_rows(outs["d"])]
    print(f"(d) resumed: exit {code}; " + ", ".join(f"{origins.count(o)} {o}" for o in ("kept", "restarted", "ran")))
    if code != 0 or origins.count("restarted") != statuses.count("interrupted"):
        failures.append(f"(d) resumed: exit code {code}, {origins.count('restarted')} runs restarted")

    rows = {k: read_rows(out) for k, out in outs.items()}
    if len(rows["a"]) != RUNS or any(row["status"] != "ok" for row in rows["a"]):
        failures.append("(a) results.csv: not every run ok")
    for k in ("b", "c", "d"):
        if comparable(rows[k]) != comparable(rows["a"]):
            failures.append(f"results.csv of ({k}) differs from (a)")
        for row in rows["a"]:
            for d in compare_runs(os.path.join(outs["a"], "runs", row["name"]),
                                  os.path.join(outs[k], "runs", row["name"])):
                failures.append(f"({k}) {row['name']}: {d}")
        with open(os.path.join(outs[k], "tasks.txt")) as fk, open(os.path.join(outs["a"], "tasks.txt")) as fa:
            if fk.read() != fa.read():
                failures.append(f"tasks.txt of ({k}) differs from (a)")

    # (e): a finished run of (a) with a truncated run.h5 is run again, not kept.
    first = rows["a"][0]["name"]
    snapshot = os.path.join(outs["a"], "runs", first, "run.h5")
    os.truncate(snapshot, os.path.getsize(snapshot) // 2)
    code = sweep(args.onion, sweep_file, outs["a"], 3).wait()
    origins = [row["origin"] for row in read_rows(outs["a"])]
    print(f"(e) a truncated run.h5: exit {code}; " + ", ".join(f"{origins.count(o)} {o}" for o in ("kept", "ran")))
    if code != 0 or origins[0] != "ran" or origins.count("kept") != RUNS - 1:
        failures.append(f"(e) exit code {code}, origins {origins}")
    failures += [f"(e) {first}: {d}" for d in compare_runs(os.path.join(outs["a"], "runs", first),
                                                           os.path.join(outs["b"], "runs", first))]

    for failure in failures:
        print("FAILED:", failure)
    print("same results and bit-identical runs" if not failures else f"{len(failures)} failures")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
