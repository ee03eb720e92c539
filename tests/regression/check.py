#!/usr/bin/env python3
"""Regression tests of onion: small runs compared with stored reference values.

Each case is an input file tests/regression/<case>.toml. check.py runs it with the onion
executable it is given, reads DIR/summary.json and DIR/run.h5, extracts a fixed set of key
outputs (see `extract`) and compares them with tests/regression/references.json:

  * "exact" values (run status, number of steps, steps per timestep limiter, number of
    snapshots and history rows) must match exactly;
  * "values" (final time, energies, entropy, outer radius, central density, r, v and u at
    fixed shell indices, ...) must match to the relative tolerance "rtol" of the case:
    |got - ref| <= rtol * |ref| (a reference of exactly 0 must be reproduced exactly).

Why the tolerance is tiny: the runs are deterministic (no threads, no random numbers, no
clock), so the same build reproduces every value bit for bit, and the tolerance only has to
absorb rounding that differs between compilers, flags and libm versions. rtol = 1e-9 does
that for the builds the project supports (ISO C++, no multiply-add contraction, which is
what keeps "the same bits on every machine"): measured with GCC 12, Release and Debug give
identical bits. It is far below any change of the physics: c_q = 3.99 instead of 4 moves
polytrope_mode2 by 1e-7 to 1e-3. Steps and the steps per limiter are integers and must
match exactly, so a change of the timestep logic fails even when it hardly moves the values.
A build that contracts multiply-adds (-march=native -ffp-contract=fast) differs by up to
1e-7 relative after a few thousand steps (the pulsations are neutrally stable, so rounding
differences add up as phase errors) with the same step counts: it fails at 1e-9 on purpose,
and can be checked knowingly with --rtol 1e-6.

Hand-written keys of a case in references.json, kept by --update: "note" (free text) and
"skip" (names of values not checked, with the reason in the note).

Usage (any python3 that imports numpy and h5py: on Debian /usr/bin/python3; CMake records
the one it found as ONION_PYTHON):

  python3 tests/regression/check.py --onion build/default/onion             # all cases
  python3 tests/regression/check.py --onion build/default/onion --case polytrope_mode1
  python3 tests/regression/check.py --onion build/default/onion --update    # regenerate

--update reruns the cases (all, or those given with --case) and rewrites their reference
values in references.json, keeping each case's rtol and shell indices. A new case is a new
<case>.toml here plus `--update --case <case>`. References change only when the results are
meant to change: a commit that changes references.json must say why in its message (which
change of the scheme, the set-up or the input moved which values, and by how much).

Exit code: 0 when every case matches, 1 when any value differs or a run fails, 2 on bad usage.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REFERENCES = HERE / "references.json"
DEFAULT_RTOL = 1e-9
RUN_TIMEOUT_S = 60.0

try:
    import h5py
    import numpy as np
except ImportError as e:  # pragma: no cover - depends on the interpreter
    sys.exit(f"check.py: {e}; use a python3 with numpy and h5py (on Debian: /usr/bin/python3, "
             "or ONION_PYTHON from the CMake cache)")


def shell_indices(n_zones, requested):
    """Zone indices to sample: the requested ones, or the centre, quartiles and surface."""
    if requested:
        return [int(i) for i in requested]
    return sorted({0, n_zones // 4, n_zones // 2, (3 * n_zones) // 4, n_zones - 1})


def run_onion(onion, case, out_dir):
    """Runs one case; returns (summary dict, path of run.h5). Raises RuntimeError on failure."""
    toml = HERE / f"{case}.toml"
    cmd = [str(onion), "run", str(toml), "--out", str(out_dir), "--quiet"]
    for stale in ("summary.json", "run.h5"):  # never read the outputs of an earlier run
        (out_dir / stale).unlink(missing_ok=True)
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=RUN_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise RuntimeError(f"{' '.join(cmd)}: no result after {RUN_TIMEOUT_S:g} s")
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit code {proc.returncode}\n"
                           f"{proc.stdout}{proc.stderr}".rstrip())
    with open(out_dir / "summary.json") as f:
        summary = json.load(f)
    return summary, out_dir / "run.h5"


def extract(summary, h5_path, indices):
    """The key outputs of one run: (exact values, float values)."""
    with h5py.File(h5_path, "r") as f:
        snaps = f["snapshots"]
        names = sorted(snaps)
        last = snaps[names[-1]]
        gas = last["gas"]
        r, v = gas["r"][()], gas["v"][()]
        rho, u, q = gas["rho"][()], gas["u"][()], gas["q"][()]
        hist = f["history"]
        q_max = max(float(np.max(snaps[n]["gas"]["q"][()])) for n in names)
        exact = {
            "status": summary["status"],
            "steps": int(summary["steps"]),
            "limiter_steps": {k: int(n) for k, n in summary["limiter_steps"].items()},
            "history_rows": int(hist["t"].shape[0]),
            "history_last_step": int(hist["step"][-1]),
            "n_snapshots": len(names),
            "n_zones": int(rho.shape[0]),
        }
        values = {
            "t": float(summary["t"]),
            "t_last_snapshot": float(last.attrs["t"]),
            "energy_error": float(summary["energy_error"]),
            "entropy_change_per_mass": float(summary["entropy_change_per_mass"]),
            "r_out": float(r[-1]),
            "v_out": float(v[-1]),
            "rho_c": float(rho[0]),
            "u_c": float(u[0]),
            "q_max_final": float(np.max(q)),
            "q_max_all_snapshots": q_max,
            "dt_last": float(hist["dt"][-1]),
        }
        for key in ("E_kin", "E_th", "E_pot", "E_rad", "E_tot", "S"):
            values[f"{key}_end"] = float(hist[key][-1])
        for i in indices:
            values[f"r[{i}]"] = float(r[i])
            values[f"v[{i}]"] = float(v[i])
            values[f"rho[{i}]"] = float(rho[i])
            values[f"u[{i}]"] = float(u[i])
        return exact, values


def flatten(d, prefix=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def compare(ref_case, exact, values, rtol=None):
    """Rows (name, reference, got, relative difference, tolerance) of every mismatch."""
    rtol = float(ref_case["rtol"]) if rtol is None else rtol
    bad = []
    ref_exact, got_exact = flatten(ref_case["exact"]), flatten(exact)
    for k in sorted(set(ref_exact) | set(got_exact)):
        a, b = ref_exact.get(k, "<missing>"), got_exact.get(k, "<missing>")
        if a != b:
            bad.append((k, a, b, None, "exact"))
    ref_values = ref_case["values"]
    for k in sorted(set(ref_values) | set(values)):
        if k not in values or k not in ref_values:
            bad.append((k, ref_values.get(k, "<missing>"), values.get(k, "<missing>"), None,
                        f"{rtol:.0e}"))
            continue
        a, b = float(ref_values[k]), float(values[k])
        if not math.isfinite(b) or abs(b - a) > rtol * abs(a):
            rel = abs(b - a) / abs(a) if a != 0 else math.inf
            bad.append((k, a, b, rel, f"{rtol:.0e}"))
    return bad, len(ref_exact) + len(ref_values)


def fmt(x):
    if isinstance(x, float):
        return f"{x:.17g}"
    return str(x)


def print_table(case, rows):
    head = ("quantity", "reference", "got", "rel. diff", "tolerance")
    body = [(k, fmt(a), fmt(b), "-" if rel is None else f"{rel:.3e}", tol)
            for k, a, b, rel, tol in rows]
    widths = [max(len(r[c]) for r in [head] + body) for c in range(5)]
    line = "  ".join("{:<%d}" % w for w in widths)
    print(f"regression.{case}: {len(rows)} mismatch(es)")
    print("  " + line.format(*head))
    print("  " + line.format(*("-" * w for w in widths)))
    for r in body:
        print("  " + line.format(*r))


def load_references():
    if REFERENCES.exists():
        with open(REFERENCES) as f:
            return json.load(f)
    return {"cases": {}}


def write_references(refs):
    with open(REFERENCES, "w") as f:
        json.dump(refs, f, indent=2, sort_keys=False)
        f.write("\n")


RTOL_COMMENT = (
    "rtol: relative tolerance of every entry of 'values' (|got - ref| <= rtol |ref|); "
    "'exact' entries must match exactly. The runs are deterministic, so the same build "
    "reproduces them bit for bit; rtol only absorbs rounding differences between compilers "
    "and flags. Regenerate with: python3 tests/regression/check.py --onion "
    "build/default/onion --update, and say why in the commit message.")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="See the module docstring (head of this file) for details.")
    ap.add_argument("--onion", required=True, help="path of the onion executable")
    ap.add_argument("--case", action="append", default=[],
                    help="case to run (repeatable); default: every case in references.json")
    ap.add_argument("--work-dir", help="directory for the run outputs (one folder per case); "
                    "default: a temporary directory, removed afterwards")
    ap.add_argument("--update", action="store_true",
                    help="rewrite the reference values of the cases run instead of checking")
    ap.add_argument("--rtol", type=float,
                    help="override every case's rtol, e.g. 1e-6 for a build that contracts "
                    "multiply-adds (-march=native -ffp-contract=fast), whose values differ from "
                    "the references by up to 1e-7")
    ap.add_argument("--verbose", action="store_true", help="print every value compared")
    args = ap.parse_args()

    onion = Path(args.onion)
    if not onion.is_file() or not os.access(onion, os.X_OK):
        print(f"check.py: --onion {onion}: not an executable file", file=sys.stderr)
        return 2
    refs = load_references()
    # Every <case>.toml here is a case; one without a reference fails until it has one.
    cases = args.case or sorted(set(refs["cases"]) | {p.stem for p in HERE.glob("*.toml")})
    if not cases:
        print("check.py: no cases; give --case NAME (with NAME.toml beside check.py)",
              file=sys.stderr)
        return 2
    for case in cases:
        if not (HERE / f"{case}.toml").is_file():
            print(f"check.py: --case {case}: no input file {HERE / (case + '.toml')}",
                  file=sys.stderr)
            return 2

    tmp = None
    if args.work_dir:
        work = Path(args.work_dir)
    else:
        tmp = tempfile.TemporaryDirectory(prefix="onion-regression-")
        work = Path(tmp.name)
    work.mkdir(parents=True, exist_ok=True)

    failed = []
    version = "unknown"
    for case in cases:
        ref_case = refs["cases"].get(case)
        if ref_case is None and not args.update:
            print(f"regression.{case}: FAIL, no reference in {REFERENCES.name}; generate it with "
                  f"--update --case {case}")
            failed.append(case)
            continue
        requested = (ref_case or {}).get("shell_indices")
        try:
            summary, h5 = run_onion(onion, case, work / case)
            with h5py.File(h5, "r") as f:
                n_zones = f["snapshots"][sorted(f["snapshots"])[-1]]["gas"]["rho"].shape[0]
            indices = shell_indices(n_zones, requested)
            exact, values = extract(summary, h5, indices)
            for k in (ref_case or {}).get("skip", []):
                values.pop(k, None)
        except (RuntimeError, OSError, KeyError, ValueError) as e:
            print(f"regression.{case}: FAIL, the run or its output is broken:\n  {e}")
            failed.append(case)
            continue

        if args.update:
            new = {
                "input": f"{case}.toml",
                "rtol": (ref_case or {}).get("rtol", DEFAULT_RTOL),
                "shell_indices": indices,
                "exact": exact,
                "values": values,
            }
            for key in ("note", "skip"):  # written by hand, kept by --update
                if ref_case is not None and key in ref_case:
                    new[key] = ref_case[key]
            refs["cases"][case] = new
            version = summary.get("onion_version", "unknown")
            changed = "new" if ref_case is None else (
                "unchanged" if ref_case.get("exact") == exact and ref_case.get("values") == values
                else "updated")
            print(f"regression.{case}: reference {changed} ({summary['steps']} steps, "
                  f"t = {values['t']:.6g})")
            continue

        bad, n = compare(ref_case, exact, values, args.rtol)
        if args.verbose:
            for k, v in sorted(flatten(exact).items()) + sorted(values.items()):
                print(f"  {k:28s} {fmt(v)}")
        if bad:
            print_table(case, bad)
            print(f"  (outputs kept in {work / case}" + (
                ", removed on exit: rerun with --work-dir to keep them)" if tmp else ")"))
            failed.append(case)
        else:
            rtol = float(ref_case["rtol"]) if args.rtol is None else args.rtol
            print(f"regression.{case}: OK, {n} values match ({ref_case['exact']['steps']} steps "
                  f"exact, others to rtol {rtol:.0e})")

    if args.update and failed:
        print(f"{REFERENCES.name} left as it was: a run failed")
    elif args.update:
        refs = {
            "comment": RTOL_COMMENT,
            "generated_with_onion_version": version,
            "cases": dict(sorted(refs["cases"].items())),
        }
        write_references(refs)
        print(f"wrote {REFERENCES}")
    if tmp is not None:
        tmp.cleanup()
    if failed:
        print(f"FAILED: {', '.join(failed)}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
