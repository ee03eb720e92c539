"""A numerical failure stops the run with one message naming the step, the time, the shell
and the values; a last snapshot is written, the exit code is 1, and summary.json records it.
Deliberately broken inputs, one per class of failure:
- crossing.toml: gas shells made to cross (the invariant check);
- overflow.toml: a shell thrown out so fast that its zone's volume overflows, leaving rho = 0
  (the invariant check);
- nonfinite.toml: u = 1e308 (finite, accepted by the table reader): the pressure force on the
  outer edge overflows and the edge's r and v become inf (the invariant check). The reader
  rejects non-finite numbers, and a huge velocity keeps r finite and overflows the volume
  instead (overflow.toml), so overflow inside the step is the route to non-finite values;
- expansion.toml: zones expanding many times over in one step without cooling: the
  adiabatic work of eq (14) with p^n takes u below zero (the invariant check);
- overcooling.toml: the explicit energy integrator with the cooling timestep made void
  (c_cool huge): u^{n+1} overshoots below zero (the integrator's check, prefixed by the step);
- cvode.toml, arkode.toml: a stiff integrator allowed one internal step per hydro step on
  dense hot gas: CVODE and ARKODE return CV_TOO_MUCH_WORK and ARK_TOO_MUCH_WORK.
rho < 0 and a non-finite rho cannot be reached apart from these: rho = dm / V^{n+1} is
negative only if the zone's edges crossed, infinite only if they meet, and NaN only if an
edge is non-finite, each of which is checked (and reported) first; rho = 0 is overflow.toml.
The last snapshot is at the time the message names: after the step for the invariant
checks, and at the start of the failing step for the energy integrators, which fail inside
the step after the gas has moved: the run undoes the drift and kick first
(hydro::undo_kick_drift), so that snapshot is the state of t^n (here, failing at step
1, the same as the first snapshot).
usage: invariants_test.py --onion ONION --out DIR
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import time

import h5py

p = argparse.ArgumentParser()
p.add_argument("--onion", required=True)
p.add_argument("--out", required=True)
args = p.parse_args()
here = os.path.dirname(os.path.abspath(__file__))
# case: (how the message starts, naming the step and the time; regular expressions for the
# shell and for the values). Of the identical zones of hot.txt, ARKODE names the one with the
# largest weighted error, which is a matter of rounding.
invariant = "step 1, t = "
energy = r"rho\^n = [-+.e\d]+ \(.*u\^n = [-+.e\d]+ \("  # code and cgs values
cases = {
    "crossing": (invariant, r"gas shells 5 and 6 crossed", [r"r = [.\d]+ and [.\d]+$"]),
    "overflow": (invariant, r"zone 4:", [r"rho = 0 "]),
    "nonfinite": (invariant, r"edge 40:", [r"r = inf, v = inf "]),
    "expansion": (invariant, r"zone 5:", [r"u = -\d[-+.e\d]* "]),
    "overcooling": ("step 1: energy (explicit) at t = 0, dt = ", r"zone 0:",
                    [energy, r"gives u\^\{n\+1\} = -\d"]),
    "cvode": ("step 1: energy (cvode) at t = 0, dt = ", r"zone 0:",
              [energy, r"CVODE stopped at .* with u = \d", r": CV_TOO_MUCH_WORK"]),
    "arkode": ("step 1: energy (arkode-imex) at t = 0, dt = ", r"zone \d+:",
               [energy, r"ARKStep stopped at .* with u = \d", r": ARK_TOO_MUCH_WORK"]),
}
prefix = "onion: run failed: "
failed = False
for case, (start, shell, values) in cases.items():
    out = os.path.join(args.out, case)
    begun = time.monotonic()
    proc = subprocess.run([args.onion, "run", os.path.join(here, f"{case}.toml"), "--out", out,
                           "--quiet"], capture_output=True, text=True)
    seconds = time.monotonic() - begun
    message = proc.stderr.strip()
    failure = message[len(prefix):] if message.startswith(prefix) else message
    checks = {
        "exit code 1": proc.returncode == 1,
        "one line": len(message.splitlines()) == 1,
        "names the step and time": failure.startswith(start),
        "names the shell": re.search(shell, failure) is not None,
        "names the values": all(re.search(w, failure) is not None for w in values),
    }
    summary = json.load(open(os.path.join(out, "summary.json")))
    checks["summary status failed"] = summary.get("status") == "failed"
    checks["summary holds the message"] = summary.get("failure") == failure
    t_named = re.search(r"\bt = ([^,:]+)", failure)
    with h5py.File(os.path.join(out, "run.h5"), "r") as f:
        names = sorted(f["snapshots"])
        last = f["snapshots"][names[-1]]
        checks["a last snapshot after the first"] = len(names) == 2
        checks["the last snapshot at the time named"] = (
            t_named is not None and
            math.isclose(last.attrs["t"], float(t_named.group(1)), rel_tol=1e-9, abs_tol=0.0))
        checks["the last snapshot readable"] = all(
            last["gas"][k][()].size > 0 for k in ("r", "v", "rho", "u", "p"))
    print(f"{case} ({seconds:.2f} s): {message}")
    for what, ok in checks.items():
        print(f"  [{'pass' if ok else 'FAIL'}] {what}")
    failed |= not all(checks.values())
sys.exit(1 if failed else 0)
