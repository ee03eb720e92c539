"""A numerical failure stops the run with one message naming the step, the time, the shell
and the values; a last snapshot is written, the exit code is 1, and summary.json records it.
Deliberately broken inputs: gas shells made to cross (crossing.toml), and a shell thrown out
so fast that its zone's volume overflows, leaving rho = 0 (overflow.toml).
usage: invariants_test.py --onion ONION --out DIR
"""
import argparse
import json
import os
import subprocess
import sys

import h5py

p = argparse.ArgumentParser()
p.add_argument("--onion", required=True)
p.add_argument("--out", required=True)
args = p.parse_args()
here = os.path.dirname(os.path.abspath(__file__))
cases = {"crossing": ("gas shells", "crossed"), "overflow": ("zone", "rho = 0")}
failed = False
for case, words in cases.items():
    out = os.path.join(args.out, case)
    proc = subprocess.run([args.onion, "run", os.path.join(here, f"{case}.toml"), "--out", out,
                           "--quiet"], capture_output=True, text=True)
    message = proc.stderr.strip()
    checks = {
        "exit code 1": proc.returncode == 1,
        "one line": len(message.splitlines()) == 1,
        "names the step and time": "step 1, t = " in message,
        "names the shell and the values": all(w in message for w in words),
    }
    summary = json.load(open(os.path.join(out, "summary.json")))
    checks["summary status failed"] = summary.get("status") == "failed"
    checks["summary holds the message"] = words[1] in summary.get("failure", "")
    with h5py.File(os.path.join(out, "run.h5"), "r") as f:
        names = sorted(f["snapshots"])
        checks["a last snapshot after the first"] = (len(names) == 2 and
                                                     f["snapshots"][names[-1]].attrs["t"] > 0)
    print(f"{case}: {message}")
    for what, ok in checks.items():
        print(f"  [{'pass' if ok else 'FAIL'}] {what}")
    failed |= not all(checks.values())
sys.exit(1 if failed else 0)
