"""Bad values of the command line's own options: each must exit 2 with one line on stderr that
names the option and the value, and write nothing to stdout.

A restart whose run.t_end is not after its checkpoint's time is refused the same way.

usage: bad_options.py --onion ONION --out DIR
"""
import argparse
import os
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")

# (arguments, text the one line must contain)
CASES = [
    (["parcel", "--mode", "adiabatic"], "--mode adiabatic: must be isochoric or isobaric"),
    (["parcel", "--nH", "-1"], "--nH -1"),
    (["parcel", "--T0", "1e4", "--T-end", "2e4"], "--T-end"),
    (["parcel", "--dt", "0"], "--dt 0"),
    (["parcel", "--z", "-2"], "--z -2"),
    (["parcel", "--integrator", "rk4"], "rk4"),
    # What the command-line parser itself refuses (issue 22, item 8).
    ([], "subcommand"),
    (["run", "x.toml", "--bogus"], "--bogus"),
    (["sweep", "f.toml", "--jobs", "0"], "--jobs"),
    (["cooling-curve", "--nH", "abc"], "abc"),
    # Values the commands could not compute with (issue 22, item 10): a hang, overflows.
    (["white-frenk", "--step", "1e-12"], "--step 1e-12: must be > 0 and give at most 100000"),
    (["white-frenk", "--from", "300", "--to", "300"], "--from 300 --to 300: need 0 <= --from"),
    (["cooling-curve", "--t-max", "1e300"], "--t-max 1e+300: need 1 <= t-min < t-max <= 1e+12"),
    (["cooling-curve", "--t-min", "1e-300"], "--t-min 1e-300"),
    (["cooling-curve", "--nH", "1e-300"], "--nH 1e-300: must be in [1e-12, 1e+12]"),
    (["parcel", "--T0", "1e300"], "--T0 1e+300: must be in (0, 1e+12]"),
    (["parcel", "--nH", "1e300"], "--nH 1e+300: must be in [1e-12, 1e+12]"),
    (["similarity", "--gamma", "1e300"], "gamma = 1e+300: must be in (4/3, 100]"),
    (["cooling-curve", "--uvb", "{table8}"], "8 columns; a TREECOOL row has 7"),
]


def write_files(out):
    """The broken input files the cases name, by their {name} in CASES."""
    files = {"table8": os.path.join(out, "treecool8.txt")}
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
    polytrope = os.path.join(ROOT, "examples", "polytrope.toml")
    ckpt = os.path.join(args.out, "past-end")
    subprocess.run([args.onion, "run", polytrope, "--quiet", "--out", ckpt,
                    "--set", "run.t_end=2", "--set", "output.checkpoint_every_steps=200",
                    "--set", "output.snapshot_every=0"], check=True, capture_output=True)
    cases = CASES + [(["run", "--restart", ckpt, "--set", "run.t_end=0.5", "--quiet"],
                      "run.t_end = 0.5 is not after the checkpoint's t = ")]
    files = write_files(args.out)
    cases = [([arg.format(**files) for arg in argv], text) for argv, text in cases]
    failed = 0
    for argv, text in cases:
        p = subprocess.run([args.onion, *argv], capture_output=True, text=True, timeout=60)
        lines = p.stderr.strip().splitlines()
        ok = p.returncode == 2 and len(lines) == 1 and text in lines[0] and not p.stdout
        print(("ok   " if ok else "FAIL ") + " ".join(argv) + f": exit {p.returncode}, "
              + repr(p.stderr.strip()))
        failed += not ok
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
