"""onion sweep --plan: the plan of a sweep for a batch engine, run without the sweep.

--plan writes OUT/tasks.txt (one sh line per run, calling the onion that wrote it by its path
and keeping the run's stderr in its folder), OUT/results.csv (all pending) and OUT/slurm.sh
(a Slurm job array over the lines of the runs not finished), and runs nothing. Here the array
is run task by task as Slurm would run it (SLURM_ARRAY_TASK_ID set, from another folder),
one task before a second --plan, which must leave that run out of the array; `onion sweep`
then collects every run as kept, and the runs are bit-identical to a local sweep's.

A real Slurm is not started here: slurm-wlm needs munge and a slurmctld and slurmd configured
for the machine, which a test on a shared CI machine cannot set up. The script is run by sh
with the variables Slurm sets.
usage: plan_test.py --onion ONION --out DIR
"""
import csv
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.join(here, "..", "..")
sys.path.insert(0, os.path.join(here, "..", "determinism"))
sys.path.insert(0, os.path.join(here, "..", "cli"))
from case_runner import fresh_arguments  # noqa: E402
from check import compare_runs  # noqa: E402

SWEEP = """[sweep]
input = "{input}"

[sweep.set]
"run.t_end" = 5.0
"polytrope.relax_time" = 0.0
"initial.n_shells" = 50

[sweep.vary]
"polytrope.amplitude" = [0.01, 0.02, 0.03, 0.04]
"""


def rows(out):
    with open(os.path.join(out, "results.csv")) as f:
        return list(csv.DictReader(f))


def onion_sweep(onion, sweep_file, out, *extra):
    p = subprocess.run([onion, "sweep", sweep_file, "--out", out, "--quiet", *extra],
                       capture_output=True, text=True, timeout=300)
    if p.returncode != 0:
        raise SystemExit(f"FAIL onion sweep {' '.join(extra)}: exit {p.returncode}: {p.stderr}")
    return p.stderr


def array_task(out, task_id, cwd):
    env = dict(os.environ, SLURM_ARRAY_TASK_ID=str(task_id), SLURM_ARRAY_JOB_ID="1")
    return subprocess.run(["sh", os.path.join(out, "slurm.sh")], cwd=cwd, env=env, timeout=300).returncode


def main():
    args = fresh_arguments()
    sweep_file = os.path.join(args.out, "grid.toml")
    with open(sweep_file, "w") as f:
        f.write(SWEEP.format(input=os.path.join(root, "examples", "polytrope.toml")))
    planned, local = os.path.join(args.out, "planned"), os.path.join(args.out, "local")
    failures = []

    said = onion_sweep(args.onion, sweep_file, planned, "--plan")
    lines = open(os.path.join(planned, "tasks.txt")).read().splitlines()
    script = open(os.path.join(planned, "slurm.sh")).read()
    onion = os.path.realpath(args.onion)
    if len(lines) != 4 or not all(f"exec {onion} run " in line and "2> runs/" in line for line in lines):
        failures.append(f"tasks.txt: {lines[:1]}")
    if "#SBATCH --array=1-4\n" not in script or os.listdir(os.path.join(planned, "runs")):
        failures.append("the first plan: not an array of 4, or runs were made")
    if [r["status"] for r in rows(planned)] != ["pending"] * 4 or "sbatch" not in said:
        failures.append(f"results.csv before any task: {[r['status'] for r in rows(planned)]}")

    # One task, then a second plan: the array leaves the finished run out.
    if array_task(planned, 2, cwd=args.out) != 0:
        failures.append("array task 2 failed")
    onion_sweep(args.onion, sweep_file, planned, "--plan")
    if "#SBATCH --array=1,3-4\n" not in open(os.path.join(planned, "slurm.sh")).read():
        failures.append("the second plan's array is not 1,3-4")
    for task in (1, 3, 4):
        if array_task(planned, task, cwd="/") != 0:
            failures.append(f"array task {task} failed")
    if not all(os.path.exists(os.path.join(planned, "runs", r["name"], "stderr.txt")) for r in rows(planned)):
        failures.append("a task's stderr.txt is missing")

    onion_sweep(args.onion, sweep_file, planned)  # collects
    collected = rows(planned)
    if [(r["status"], r["origin"]) for r in collected] != [("ok", "kept")] * 4:
        failures.append(f"collected: {[(r['status'], r['origin']) for r in collected]}")
    onion_sweep(args.onion, sweep_file, local, "--jobs", "2")
    for r in rows(local):
        differences = compare_runs(os.path.join(local, "runs", r["name"]),
                                   os.path.join(planned, "runs", r["name"]))
        if differences:
            failures.append(f"{r['name']}: {'; '.join(differences[:3])}")
    print("plan_test: the job array was run by sh with SLURM_ARRAY_TASK_ID, not by a Slurm "
          "(none is started on this machine)")
    for f in failures:
        print("FAIL", f)
    print("ok" if not failures else f"{len(failures)} failures")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
