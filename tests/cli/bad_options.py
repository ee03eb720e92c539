"""Bad values of the command line's own options: each must exit 2 with one line on stderr that
names the option and the value, and write nothing to stdout.

A restart whose run.t_end is not after its checkpoint's time is refused the same way.

usage: bad_options.py --onion ONION --out DIR
"""
import argparse
import contextlib
import os
import resource
import shutil
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
POLYTROPE = os.path.join(ROOT, "examples", "polytrope.toml")
COLLAPSE = os.path.join(ROOT, "examples", "collapse.toml")
MIXED_TOPHAT = os.path.join(ROOT, "tests", "regression", "mixed_tophat.toml")

# (arguments, text the one line must contain[, limit of the address space in bytes]); {name} in
# them is a file of write_files.
CASES = [
    (["parcel", "--mode", "adiabatic"], "--mode adiabatic: must be isochoric or isobaric"),
    (["parcel", "--nH", "-1"], "--nH -1"),
    (["parcel", "--T-start", "1e4", "--T-end", "2e4"], "--T-end"),
    (["parcel", "--dt", "0"], "--dt 0"),
    (["parcel", "--z", "-2"], "--z -2"),
    (["parcel", "--integrator", "rk4"], "rk4"),
    # What the command-line parser itself refuses (issue 22, item 8).
    ([], "subcommand"),
    (["run", "x.toml", "--bogus"], "--bogus"),
    (["run", POLYTROPE, "--wall-limit", "1:61:00"],
     "--wall-limit 1:61:00: must be a time as sbatch --time takes it"),
    (["run", POLYTROPE, "--wall-limit", "0"], "--wall-limit 0: must be longer than 0"),
    (["run", "--check", MIXED_TOPHAT, "--set", "run.t_end=0.5"], "run.t_end = 0.5 is not after"),
    (["sweep", "f.toml", "--jobs", "0"], "--jobs"),
    (["cooling-curve", "--nH", "abc"], "abc"),
    # [cosmology] models and their density parameters (issue 23).
    (["cosmology", "--z-min", "3", "--z-max", "1"], "--z-min 3 --z-max 1: need 0 <= z-min < z-max"),
    (["cosmology", "--points", "1"], "--points 1: need at least 2"),
    (["cosmology", "--set", "cosmology.model=lambda"], "cosmology.model=lambda: must be one of eds, lcdm, open"),
    (["cosmology", "--set", "cosmology.model=lcdm", "--set", "cosmology.omega_lambda=0.5"],
     "model \"lcdm\" is flat: omega_lambda = 1 - omega_m"),
    (["cosmology", "--set", "cosmology.model=open", "--set", "cosmology.omega_m=1"],
     "model \"open\" needs omega_lambda = 0 and omega_m < 1"),
    (["cosmology", "--set", "cosmology.omega_m=0.3"], "needs omega_m = 1 and omega_lambda = 0"),
    (["cosmology", "--set", "cosmology.model=lcdm", "--set", "cosmology.omega_b=0.5"],
     "[cosmology] omega_b = 0.5 must be <= omega_m = 0.3111"),
    (["run", "--check", POLYTROPE, "--set", "cosmology.model=lcdm"],
     "[cosmology] model = \"lcdm\" needs [initial] profile = \"peak\""),
    # Values the commands could not compute with (issue 22, item 10): a hang, overflows.
    (["white-frenk", "--step", "1e-12"], "--step 1e-12: must be > 0 and give at most 100000"),
    (["white-frenk", "--from", "300", "--to", "300"], "--from 300 --to 300: need 0 <= --from"),
    (["cooling-curve", "--T-max", "1e300"], "--T-max 1e+300: need 1 <= T-min < T-max <= 1e+12"),
    (["cooling-curve", "--T-min", "1e-300"], "--T-min 1e-300"),
    (["cooling-curve", "--nH", "1e-300"], "--nH 1e-300: must be in [1e-12, 1e+12]"),
    (["parcel", "--T-start", "1e300"], "--T-start 1e+300: must be in (0, 1e+12]"),
    (["parcel", "--nH", "1e300"], "--nH 1e+300: must be in [1e-12, 1e+12]"),
    (["similarity", "--gamma", "1e300"], "gamma = 1e+300: must be in (4/3, 100]"),
    (["cooling-curve", "--uvb", "{table8}"], "8 columns; a TREECOOL row has 7"),
    (["white-frenk", "--z", "-2"], "--z -2: must be in (-1, 1000]"),
    # Output folders that cannot be made, and values with no key in the message before
    # (issue 22, item 8).
    (["run", POLYTROPE, "--out", "{file}"], "cannot create the folder '{file}': Not a directory"),
    (["run", POLYTROPE, "--out", "{file}/run"], "cannot create the folder '{file}/run'"),
    (["run", POLYTROPE, "--out", "{long}"], "File name too long"),
    (["sweep", "{sweep}", "--out", "{file}"], "cannot create the folder '{file}/runs'"),
    (["run", COLLAPSE, "--set", "peak.filter_mass=1e300"],
     "--set peak.filter_mass=1e300: must be in (0, 1e+20]"),
    (["run", "/dev/zero"], "/dev/zero: larger than an input file may be", 1 << 30),  # under 1 GiB of memory
    # Polytropes with no equilibrium to start from (issue 22, items 8 and 9).
    (["run", POLYTROPE, "--set", "polytrope.relax_time=0", "--set", "gas.gamma=1.4"],
     "[gas] gamma = 1.4, relax_time = 0 and mode = 1: the modes need the sampled equilibrium"),
    (["run", POLYTROPE, "--set", "polytrope.index=0.01"],
     "[polytrope] index = 0.01 with [gas] gamma = 1.6666666666666667: the gas holds 0.00667"),
    (["run", POLYTROPE, "--set", "polytrope.index=0", "--set", "polytrope.mode=0"],
     "--set polytrope.index=0: must be in (0, 5)"),
    (["run", POLYTROPE, "--set", "polytrope.mode=20", "--set", "polytrope.amplitude=0.1",
      "--set", "initial.n_shells=50", "--set", "polytrope.relax_time=0"],
     "[polytrope] mode = 20 with amplitude = 0.1 on [initial] n_shells = 50: the mode moves edge"),
    (["run", POLYTROPE, "--set", "polytrope.index=3"], "no radial modes"),
    # A run that would make no step (issue 21): a top hat's clock starts at t_i = 1.
    (["run", MIXED_TOPHAT, "--set", "run.t_end=0.5"],
     "run.t_end = 0.5 is not after the start of the run, t = 1 (code time; the problem's clock"),
]


def damaged_copy(run, copy):
    """A copy of the run folder `run` with one bit of its checkpoint's gas.r flipped."""
    import h5py
    shutil.rmtree(copy, ignore_errors=True)
    shutil.copytree(run, copy)
    checkpoint = os.path.join(copy, "checkpoint.h5")
    with h5py.File(checkpoint, "r") as f:
        at = f["arrays"]["gas.r"].id.get_chunk_info(0).byte_offset + 8 * 10
    with open(checkpoint, "r+b") as f:
        f.seek(at)
        byte = f.read(1)[0]
        f.seek(at)
        f.write(bytes([byte ^ 1]))
    return copy


def truncated_copy(run, copy, part):
    """A copy of the run folder `run` with the file `part` cut to half its length."""
    shutil.rmtree(copy, ignore_errors=True)
    shutil.copytree(run, copy)
    path = os.path.join(copy, part)
    os.truncate(path, os.path.getsize(path) // 2)
    return copy


def write_files(out):
    """The files and paths the cases name, by their {name} in CASES."""
    files = {"table8": os.path.join(out, "treecool8.txt"), "file": os.path.join(out, "a-file"),
             "long": os.path.join(out, "x" * 300), "sweep": os.path.join(out, "sweep.toml")}
    with open(files["file"], "w") as f:
        f.write("not a folder\n")
    with open(files["sweep"], "w") as f:
        f.write(f'[sweep]\ninput = "{POLYTROPE}"\n[sweep.vary]\n"polytrope.amplitude" = [0.01]\n')
    with open(os.path.join(ROOT, "fuzz", "seeds", "treecool.txt")) as f:
        rows = f.read().splitlines()
    first = next(i for i, row in enumerate(rows) if row and not row.startswith("#"))
    rows[first] += " 1.0"  # an eighth column
    with open(files["table8"], "w") as f:
        f.write("\n".join(rows) + "\n")
    return files


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--onion", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    # A checkpoint at t > 1 to restart from with an end before it.
    polytrope = POLYTROPE
    ckpt = os.path.join(args.out, "past-end")
    subprocess.run([args.onion, "run", polytrope, "--quiet", "--out", ckpt,
                    "--set", "run.t_end=2", "--set", "output.checkpoint_every_steps=200",
                    "--set", "output.snapshot_every=0"], check=True, capture_output=True)
    damaged = damaged_copy(ckpt, os.path.join(args.out, "damaged"))
    truncated = truncated_copy(ckpt, os.path.join(args.out, "truncated"), "run.h5")
    cases = CASES + [(["run", "--restart", ckpt, "--set", "run.t_end=0.5", "--quiet"],
                      "run.t_end = 0.5 is not after the checkpoint's t = "),
                     (["run", "--restart", damaged, "--quiet"],
                      f"cannot restart from '{damaged}/checkpoint.h5': dataset gas.r unreadable "
                      "or damaged (its checksum does not match)"),
                     (["run", "--restart", truncated, "--quiet"],
                      f"cannot restart in '{truncated}': run.h5 is missing or damaged")]
    files = write_files(args.out)
    cases = [([arg.format(**files) for arg in argv], text.format(**files), *limit)
             for argv, text, *limit in cases]
    with read_only_folder(args.out) as ro:
        if ro:
            cases += [(["run", POLYTROPE, "--out", os.path.join(ro, "run")],
                       "Read-only file system"),
                      (["run", POLYTROPE, "--out", ro], f"cannot open '{ro}/run.lock'")]
        failed = run_cases(args.onion, cases)
    sys.exit(1 if failed else 0)


@contextlib.contextmanager
def read_only_folder(out):
    """A read-only filesystem (a tmpfs mounted ro), or None with a message where this process
    may not mount one (not root)."""
    folder = os.path.join(out, "read-only")
    os.makedirs(folder, exist_ok=True)
    mounted = os.geteuid() == 0 and subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "ro,size=64k", "tmpfs", folder], capture_output=True).returncode == 0
    if not mounted:
        print("skipped: the read-only filesystem cases (mounting a tmpfs needs root)")
    try:
        yield folder if mounted else None
    finally:
        if mounted:
            subprocess.run(["umount", folder], check=True)


def limited(address_space):
    def apply():
        resource.setrlimit(resource.RLIMIT_AS, (address_space, address_space))
    return apply


def runs_under_limit(onion, address_space):
    """Whether onion starts at all under this address-space limit: a build with the address
    sanitizer reserves terabytes of shadow memory first, and cannot."""
    p = subprocess.run([onion, "--version"], capture_output=True, preexec_fn=limited(address_space))
    return p.returncode == 0


def run_cases(onion, cases):
    failed = 0
    for argv, text, *limit in cases:
        if limit and not runs_under_limit(onion, limit[0]):
            print("skipped " + " ".join(argv) + ": this build cannot run under a memory limit "
                  "(the address sanitizer's shadow memory)")
            continue
        p = subprocess.run([onion, *argv], capture_output=True, text=True, timeout=60,
                           preexec_fn=limited(limit[0]) if limit else None)
        lines = p.stderr.strip().splitlines()
        ok = p.returncode == 2 and len(lines) == 1 and text in lines[0] and not p.stdout
        print(("ok   " if ok else "FAIL ") + " ".join(argv) + f": exit {p.returncode}, "
              + repr(p.stderr.strip()))
        failed += not ok
    return failed


if __name__ == "__main__":
    main()
