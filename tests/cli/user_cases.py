"""What a user meets around a run (issue 21), case by case: a finished run.h5 read alone after
it is copied elsewhere, the build and the --out a run records, `--set` before the input file,
`onion --version`, `run --check`, `run --wall-limit` with the restart that continues it, and
the unit of every dataset as astropy and unyt read it, and a run started several times by an
MPI launcher.
Each case prints ok or FAIL with why.

usage: user_cases.py --onion ONION --out DIR
"""
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
import tomllib

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from case_runner import run_cases  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "determinism"))
from check import compare_runs  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
POLYTROPE = os.path.join(ROOT, "examples", "polytrope.toml")
SHORT = ["--set", "polytrope.relax_time=0", "--set", "initial.n_shells=50", "--set", "run.t_end=2"]


def onion(args, *argv):
    p = subprocess.run([args.onion, *argv], capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def version_lines(args):
    code, out, _ = onion(args, "--version")
    return code, dict(line.split(": ", 1) for line in out.strip().splitlines()[1:]), out


def copied_alone(args, out):
    """A finished run.h5 copied away from its folder holds every snapshot and the history."""
    run = os.path.join(out, "run")
    code, _, err = onion(args, "run", POLYTROPE, "--out", run, "--quiet", *SHORT)
    if code != 0:
        return f"run: exit {code}, {err!r}"
    alone = os.path.join(out, "elsewhere", "copy.h5")
    os.makedirs(os.path.dirname(alone), exist_ok=True)
    shutil.copy(os.path.join(run, "run.h5"), alone)
    shutil.rmtree(run)
    with h5py.File(alone, "r") as f:
        names = sorted(f["snapshots"])
        r = [f["snapshots"][n]["gas"]["r"][()] for n in names]
        t = f["history"]["t"][()]
        if f.attrs["layout"] != "self-contained" or len(names) < 3 or len(t) < 10:
            return f"layout {f.attrs['layout']!r}, {len(names)} snapshots, {len(t)} history rows"
        if any(len(x) != 51 for x in r) or t[-1] != f["snapshots"][names[-1]].attrs["t"]:
            return "snapshots or history incomplete"
    return ""


def killed_copy_fails_loudly(args, out):
    """The index of a killed run, copied without its parts: reading a snapshot raises, the
    history (held in the index) is whole."""
    run = os.path.join(out, "killed")
    proc = subprocess.Popen([args.onion, "run", POLYTROPE, "--out", run, "--quiet",
                             "--set", "polytrope.relax_time=0", "--set", "run.t_end=1000",
                             "--set", "output.snapshot_every=0.01"])
    while not os.path.exists(os.path.join(run, "run.h5")):
        time.sleep(0.02)
    time.sleep(1.0)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    alone = os.path.join(out, "killed-copy.h5")
    shutil.copy(os.path.join(run, "run.h5"), alone)
    with h5py.File(alone, "r") as f:
        if "index" not in f.attrs["layout"] or len(f["snapshots"]) == 0:
            return f"layout {f.attrs['layout']!r}, {len(f['snapshots'])} snapshots"
        try:
            f["snapshots"]["000000"]["gas"]["r"][()]
            return "a snapshot read without its file"
        except KeyError as e:
            if "external" not in str(e):
                return f"unexpected error {e}"
        if len(f["history"]["t"][()]) == 0:
            return "no history"
    return ""


def provenance(args, out):
    """run.h5 and summary.json carry what --version says; /config the --out given."""
    code, lines, text = version_lines(args)
    if code != 0 or not {"git commit", "build", "libraries"} <= set(lines):
        return f"--version: exit {code}, {text!r}"
    if f"HDF5 {h5py.version.hdf5_version}" not in lines["libraries"]:
        return f"--version names HDF5 other than h5py's {h5py.version.hdf5_version}: {lines['libraries']}"
    run = os.path.join(out, "provenance")
    code, _, err = onion(args, "run", POLYTROPE, "--out", run, "--quiet", *SHORT)
    if code != 0:
        return f"run: exit {code}, {err!r}"
    with h5py.File(os.path.join(run, "run.h5"), "r") as f:
        attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
        config = tomllib.loads(f["config"].asstr()[()])
    with open(os.path.join(run, "summary.json")) as f:
        build = json.load(f)["build"]
    if attrs["git_commit"] != lines["git commit"] or build["git_commit"] != lines["git commit"]:
        return f"git commit {attrs['git_commit']!r} / {build['git_commit']!r} != {lines['git commit']!r}"
    if not lines["libraries"].startswith(attrs["libraries"]) or build["libraries"] != attrs["libraries"]:
        return f"libraries {attrs['libraries']!r} / {build['libraries']!r}"
    if not lines["build"].startswith(build["build_type"]) or attrs["build"] != lines["build"]:
        return f"build {attrs['build']!r} != {lines['build']!r}"
    if config["output"]["dir"] != run:
        return f"/config output.dir = {config['output']['dir']!r}, run in {run!r}"
    return ""


def set_before_input(args, out):
    """--set may come before the input file."""
    run = os.path.join(out, "set-first")
    code, _, err = onion(args, "run", "--set", "initial.n_shells=40", "--set", "polytrope.relax_time=0",
                         "--set", "run.t_end=1", POLYTROPE, "--out", run, "--quiet")
    if code != 0:
        return f"exit {code}, {err!r}"
    with h5py.File(os.path.join(run, "run.h5"), "r") as f:
        zones = len(f["snapshots"]["000000"]["gas"]["rho"][()])
    return "" if zones == 40 else f"{zones} zones, not 40"


def cooling_curve_spacing(args, out):
    """--points-per-dex is the spacing given: 1/20 dex from --T-min, up to --T-max."""
    code, text, err = onion(args, "cooling-curve", "--T-min", "6309.57", "--T-max", "1e9",
                            "--points-per-dex", "20")
    if code != 0:
        return f"exit {code}, {err!r}"
    rows = [line.split(",") for line in text.strip().splitlines() if line[:1].isdigit()]
    T = [float(row[0]) for row in rows]
    steps = [math.log10(b / a) for a, b in zip(T, T[1:])]
    if abs(T[0] - 6309.57) > 1e-6 * 6309.57 or T[-1] > 1e9 or max(abs(s - 0.05) for s in steps) > 1e-9:
        return f"{len(T)} points from {T[0]} to {T[-1]}, steps {min(steps):.6f}-{max(steps):.6f} dex"
    return "" if len(T) == 105 else f"{len(T)} points, not 105"


def check_prints_resolved(args, out):
    """run --check prints every key resolved (the --set and --out given) and writes nothing."""
    run = os.path.join(out, "never")
    code, text, err = onion(args, "run", "--check", POLYTROPE, "--out", run, *SHORT)
    if code != 0 or err:
        return f"exit {code}, stderr {err!r}"
    config = tomllib.loads(text)
    if config["initial"]["n_shells"] != 50 or config["output"]["dir"] != run:
        return f"n_shells {config['initial']['n_shells']}, dir {config['output']['dir']!r}"
    if "mode" not in config["polytrope"] or "c_q" not in config["scheme"]:
        return "keys left at their defaults are missing"
    if os.path.exists(run) or os.path.exists(out):
        return "--check wrote a folder"
    code, text, err = onion(args, "run", "--check", POLYTROPE, "--set", "gas.gamma=0.5")
    lines = err.strip().splitlines()
    if code != 2 or text or len(lines) != 1 or "gas.gamma=0.5: must be > 1" not in lines[0]:
        return f"bad input under --check: exit {code}, stdout {text[:40]!r}, stderr {lines!r}"
    return ""


def wall_limit_then_restart(args, out):
    """--wall-limit 0:01 ends a run at once (its reserve is a second at least) with a checkpoint
    and exit code 3, before the second is up; --restart then finishes it, bit-identical to the
    run never stopped. (When a longer limit stops a run is the unit test's, test_wall_limit.)"""
    limited, whole = os.path.join(out, "limited"), os.path.join(out, "whole")
    sets = ["--set", "polytrope.relax_time=0", "--set", "initial.n_shells=100",
            "--set", "run.t_end=150"]
    code, _, err = onion(args, "run", POLYTROPE, "--out", limited, "--quiet", *sets,
                         "--wall-limit", "0:01")
    lines = err.strip().splitlines()
    if code != 3 or len(lines) != 1 or "before the wall-clock limit --wall-limit 0:01" not in lines[0]:
        return f"exit {code}, stderr {lines!r}"
    with open(os.path.join(limited, "summary.json")) as f:
        summary = json.load(f)
    if summary["status"] != "interrupted" or not summary["wall_seconds"] < 1.0 or summary["steps"] < 1:
        return f"summary {summary['status']}, {summary['wall_seconds']} wall s, {summary['steps']} steps"
    if not os.path.exists(os.path.join(limited, "checkpoint.h5")):
        return "no checkpoint"
    code, _, err = onion(args, "run", "--restart", limited, "--quiet")
    if code != 0:
        return f"restart: exit {code}, {err!r}"
    code, _, err = onion(args, "run", POLYTROPE, "--out", whole, "--quiet", *sets)
    differences = compare_runs(whole, limited) if code == 0 else [f"exit {code}, {err!r}"]
    return "; ".join(differences[:5])


def units_parse(args, out):
    """Every dataset of run.h5 says its cgs unit in words astropy and unyt both parse, and the
    factor to it, consistent with the run's [units] (a collapse in cosmic units, where no
    factor is 1)."""
    import astropy.units as u
    import unyt
    run = os.path.join(out, "collapse")
    code, _, err = onion(args, "run", os.path.join(ROOT, "examples", "collapse.toml"), "--out", run,
                         "--quiet", "--set", "initial.n_shells=50", "--set", "run.max_steps=20")
    if code != 0:
        return f"run: exit {code}, {err!r}"
    datasets = []
    with h5py.File(os.path.join(run, "run.h5"), "r") as f:
        f.visititems(lambda name, obj: datasets.append((name, dict(obj.attrs)))
                     if isinstance(obj, h5py.Dataset) and name != "config" else None)
        config = tomllib.loads(f["config"][()].decode())
        r = f["snapshots/000000/gas/r"]
        r_kpc = (r[-1] * r.attrs["to_cgs"] * u.Unit(r.attrs["unit"])).to(u.kpc).value
        r_unyt = float(unyt.unyt_quantity(r[-1] * r.attrs["to_cgs"], r.attrs["unit"]).to("kpc"))
        G = 6.674e-8
        length, mass = (f["snapshots/000000/gas/r"].attrs["to_cgs"], f["snapshots/000000/gas/m"].attrs["to_cgs"])
        v = f["snapshots/000000/gas/v"].attrs["to_cgs"]
        t = f["history/t"].attrs["to_cgs"]
    for name, attrs in datasets:
        if "unit" not in attrs or "to_cgs" not in attrs:
            return f"{name}: attributes {sorted(attrs)}"
        try:
            u.Unit(attrs["unit"])
            unyt.Unit(attrs["unit"] or "dimensionless")
        except Exception as e:  # noqa: BLE001 (either library's parse error)
            return f"{name}: unit {attrs['unit']!r}: {e}"
        if not attrs["to_cgs"] > 0:
            return f"{name}: to_cgs {attrs['to_cgs']}"
    if len(datasets) < 30:
        return f"only {len(datasets)} datasets"
    # Cosmic units: the mass unit is M_f; astropy's and unyt's kpc differ by 2e-10.
    m_f = config["peak"]["filter_mass"] * 1.98847e33
    if abs(mass / m_f - 1) > 1e-9 or abs(r_unyt / r_kpc - 1) > 1e-8:
        return f"mass to_cgs {mass} against M_f {m_f} g; {r_kpc} kpc against {r_unyt}"
    time = (length ** 3 / (G * mass)) ** 0.5
    if abs(t / time - 1) > 1e-3 or abs(v / (length / time) - 1) > 1e-3:
        return f"time {t} s, velocity {v} cm/s, against sqrt(L^3/GM) = {time} s"
    return ""


def refused_under_mpi(args, out):
    """N copies of `onion run` from one MPI launcher are refused: rank 0 says why in one line,
    every rank exits 2, nothing is written. The launchers' variables stand for mpirun here;
    with Open MPI's mpirun on the machine, it is run for real too."""
    run = os.path.join(out, "mpi")
    argv = [args.onion, "run", POLYTROPE, "--out", run, *SHORT]
    for size, rank in (("OMPI_COMM_WORLD_SIZE", "OMPI_COMM_WORLD_RANK"), ("PMI_SIZE", "PMI_RANK")):
        for r in ("0", "1"):
            p = subprocess.run(argv, capture_output=True, text=True, timeout=60,
                               env=dict(os.environ, **{size: "3", rank: r}))
            lines = p.stderr.strip().splitlines()
            expected = 1 if r == "0" else 0
            if p.returncode != 2 or len(lines) != expected or (lines and "MPI launcher started 3" not in lines[0]):
                return f"{size} = 3, rank {r}: exit {p.returncode}, stderr {lines!r}"
    if os.path.exists(run):
        return "a refused run wrote its folder"
    p = subprocess.run(argv, capture_output=True, text=True, timeout=60,
                       env=dict(os.environ, OMPI_COMM_WORLD_SIZE="1", OMPI_COMM_WORLD_RANK="0"))
    if p.returncode != 0:
        return f"one rank: exit {p.returncode}, {p.stderr!r}"
    mpirun = shutil.which("mpirun")
    if mpirun and "Open MPI" not in subprocess.run([mpirun, "--version"], capture_output=True,
                                                   text=True, timeout=30).stdout:
        mpirun = None  # its options differ (MPICH)
    if mpirun:
        shutil.rmtree(run)
        p = subprocess.run([mpirun, "--allow-run-as-root", "--oversubscribe", "-n", "2", *argv],
                           capture_output=True, text=True, timeout=120)
        if p.returncode == 0 or "MPI launcher started 2" not in p.stderr or os.path.exists(run):
            return f"mpirun -n 2: exit {p.returncode}, {p.stderr[:200]!r}"
    else:
        print("     (no Open MPI mpirun on this machine: the launchers' variables only)")
    return ""


def huge_spectrum_finishes(args, out):
    """A UV spectrum with a J_nu of 2e67 (an input the fuzzer found) computes its rates in
    seconds: the adaptive Simpson rule stops at rounding instead of splitting every interval
    to its depth limit."""
    table = os.path.join(os.path.dirname(os.path.abspath(__file__)), "spectrum_huge.txt")
    code, _, err = onion(args, "cooling-curve", "--set", "cooling.uvb=spectrum",
                         "--set", f"cooling.uvb_file={table}", "--points-per-dex", "5")
    return "" if code in (0, 2) else f"exit {code}, {err[-200:]!r}"


CASES = [copied_alone, killed_copy_fails_loudly, provenance, set_before_input, cooling_curve_spacing,
         check_prints_resolved, wall_limit_then_restart, units_parse, refused_under_mpi,
         huge_spectrum_finishes]


def main():
    run_cases(CASES)


if __name__ == "__main__":
    main()
