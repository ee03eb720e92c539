"""onion sweep --mpi: the sweep of a local `onion sweep --jobs 1`, over the ranks of an MPI job.

A grid of short runs (examples/polytrope.toml, 6 amplitudes, the last of which fails) is swept
(a) locally, one run at a time, and (b) by `mpirun -n 3 onion sweep --mpi` (rank 0 hands the
runs out, ranks 1 and 2 run them in-process). Both must exit 1 (a run failed), their
results.csv must be identical apart from wall_seconds and origin, every run folder
bit-identical (tests/determinism/check.py) and tasks.txt the same; rank 0 prints the local
sweep's progress lines. (c) One finished run's folder is deleted and the same mpirun command
resumes: that run alone runs again, the others are kept, and the folder is bit-identical
again. (d) A bad sweep file, and meaningless requests, exit 2 with one line from onion: --mpi
with --jobs or --plan, --mpi on one rank or without mpirun, and onion sweep without --mpi under
mpirun -n 2; nothing is written.
usage: mpi_test.py --onion ONION --out DIR --mpiexec MPIEXEC ('' if the build has no MPI)
"""
import csv
import os
import shutil
import subprocess
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.join(here, "..", "..")
sys.path.insert(0, os.path.join(here, "..", "determinism"))
sys.path.insert(0, os.path.join(here, "..", "cli"))
from case_runner import fresh_arguments  # noqa: E402
from check import compare_runs  # noqa: E402

# Under half a second a run, on a scheme coarse enough (no artificial viscosity, timesteps up
# to the Courant limit) that the largest amplitude fails (a negative energy at step 80).
SWEEP = """[sweep]
input = "{input}"

[sweep.set]
"run.t_end" = 5.0
"polytrope.relax_time" = 0.0
"initial.n_shells" = 50
"scheme.c_q" = 0.0
"scheme.c_courant" = 1.0
"scheme.c_vel" = 10.0
"scheme.c_acc" = 10.0
"scheme.c_dyn" = 10.0

[sweep.vary]
"polytrope.amplitude" = [0.01, 0.02, 0.03, 0.04, 0.05, 0.5]
"""
RUNS = 6
BOOKKEEPING = ("wall_seconds", "origin")
# Open MPI refuses root without these, and 3 ranks on fewer cores without --oversubscribe.
ROOT_OK = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}


def rows(out):
    with open(os.path.join(out, "results.csv"), newline="") as f:
        return list(csv.DictReader(f))


def comparable(table):
    return [{k: v for k, v in row.items() if k not in BOOKKEEPING} for row in table]


def onion_lines(stderr):
    """onion's own lines: mpirun adds its own banner when a rank exits non-zero."""
    return [line for line in stderr.splitlines() if line.startswith("onion:")]


def main():
    args = fresh_arguments(lambda ap: ap.add_argument("--mpiexec", required=True))
    if not args.mpiexec:
        print("skipped: this build found no MPI (Debian: libopenmpi-dev openmpi-bin)")
        sys.exit(77)
    mpirun = [args.mpiexec, "--oversubscribe"]
    env = dict(os.environ, **ROOT_OK)

    def run(argv, timeout=120):
        start = time.time()
        p = subprocess.run(argv, capture_output=True, text=True, timeout=timeout, env=env, cwd=args.out)
        return p, time.time() - start

    sweep_file = os.path.join(args.out, "grid.toml")
    with open(sweep_file, "w") as f:
        f.write(SWEEP.format(input=os.path.join(root, "examples", "polytrope.toml")))
    local, mpi = os.path.join(args.out, "local"), os.path.join(args.out, "mpi")
    failures = []

    def compare(what):
        if comparable(rows(mpi)) != comparable(rows(local)):
            failures.append(f"{what}: results.csv differs from the local sweep's")
        for row in rows(local):
            failures.extend(f"{what}: {row['name']}: {d}" for d in
                            compare_runs(os.path.join(local, "runs", row["name"]),
                                         os.path.join(mpi, "runs", row["name"])))
        with open(os.path.join(mpi, "tasks.txt")) as fm, open(os.path.join(local, "tasks.txt")) as fl:
            if fm.read() != fl.read():
                failures.append(f"{what}: tasks.txt differs")

    # (a) and (b)
    p, seconds = run([args.onion, "sweep", sweep_file, "--out", local, "--jobs", "1", "--quiet"])
    print(f"(a) local --jobs 1: exit {p.returncode} in {seconds:.1f} s")
    statuses = [r["status"] for r in rows(local)]
    if p.returncode != 1 or statuses != ["ok"] * (RUNS - 1) + ["failed"]:
        failures.append(f"(a) exit {p.returncode}, statuses {statuses}")
    p, seconds = run(mpirun + ["-n", "3", args.onion, "sweep", sweep_file, "--out", mpi, "--mpi"])
    said = onion_lines(p.stderr)
    print(f"(b) mpirun -n 3 --mpi: exit {p.returncode} in {seconds:.1f} s")
    if p.returncode != 1:
        failures.append(f"(b) exit {p.returncode}: {p.stderr[-500:]!r}")
    if not said or f"{RUNS} runs in {mpi}: 0 finished before, {RUNS} to run, 2 at once" not in said[0]:
        failures.append(f"(b) first line {said[:1]}")
    if sum(f"/{RUNS} done: " in line for line in said) != RUNS or "1 of 6 runs failed" not in said[-1]:
        failures.append(f"(b) progress lines {said}")
    compare("(b)")

    # (c) resume: one finished run deleted; the rest kept.
    deleted = rows(mpi)[2]["name"]
    shutil.rmtree(os.path.join(mpi, "runs", deleted))
    p, seconds = run(mpirun + ["-n", "3", args.onion, "sweep", sweep_file, "--out", mpi, "--mpi", "--quiet"])
    origins = [r["origin"] for r in rows(mpi)]
    print(f"(c) {deleted} deleted, resumed: exit {p.returncode} in {seconds:.1f} s; " +
          ", ".join(f"{origins.count(o)} {o}" for o in ("kept", "ran")))
    if p.returncode != 1 or origins != ["kept"] * 2 + ["ran"] + ["kept"] * (RUNS - 3):
        failures.append(f"(c) exit {p.returncode}, origins {origins}")
    compare("(c)")

    # (d) one line, exit 2, for what --mpi cannot mean.
    refused = os.path.join(args.out, "refused")
    bad_file = os.path.join(args.out, "bad.toml")
    with open(bad_file, "w") as f:
        f.write(SWEEP.format(input=os.path.join(root, "examples", "polytrope.toml")).replace(
            '"polytrope.amplitude" = [', '"polytrope.amplitudes" = ['))
    for name, argv in (
            ("a bad sweep file", mpirun + ["-n", "3", args.onion, "sweep", bad_file, "--out", refused, "--mpi"]),
            ("--mpi --jobs 2", mpirun + ["-n", "3", args.onion, "sweep", sweep_file, "--out", refused, "--mpi", "--jobs", "2"]),
            ("--mpi --plan", mpirun + ["-n", "3", args.onion, "sweep", sweep_file, "--out", refused, "--mpi", "--plan"]),
            ("mpirun -n 1 --mpi", mpirun + ["-n", "1", args.onion, "sweep", sweep_file, "--out", refused, "--mpi"]),
            ("--mpi without mpirun", [args.onion, "sweep", sweep_file, "--out", refused, "--mpi"]),
            ("mpirun -n 2 without --mpi", mpirun + ["-n", "2", args.onion, "sweep", sweep_file, "--out", refused])):
        p, seconds = run(argv)
        said = onion_lines(p.stderr)
        print(f"(d) {name}: exit {p.returncode}: {said}")
        if p.returncode != 2 or len(said) != 1 or not said[0].startswith("onion: error: "):
            failures.append(f"(d) {name}: exit {p.returncode}, {p.stderr[-500:]!r}")
    if os.path.exists(refused):
        failures.append("(d) a refused sweep wrote its folder")

    for failure in failures:
        print("FAILED:", failure)
    print("the MPI sweep's results and runs are bit-identical to the local sweep's"
          if not failures else f"{len(failures)} failures")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
