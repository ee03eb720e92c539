"""Shared helpers of the cooling validations: run `onion cooling-curve` and read its CSV."""
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402,F401  (re-exported)
from onion_validation import np  # noqa: E402

# CODATA 2018 (cgs), independent of onion's constants.hpp.
K_B = 1.380649e-16
M_P = 1.67262192369e-24
M_E = 9.1093837015e-28
C_LIGHT = 2.99792458e10
SIGMA_T = 6.6524587321e-25
A_RAD = 7.565733250e-15  # 4 sigma_SB / c
H_PLANCK = 6.62607015e-27
EV = 1.602176634e-12


class Curve:
    """The columns of one cooling-curve CSV as arrays, its comment lines and photo rates."""

    def __init__(self, path):
        with open(path) as f:
            lines = f.read().splitlines()
        self.comments = [l for l in lines if l.startswith("#")]
        body = [l for l in lines if not l.startswith("#")]
        self.names = body[0].split(",")
        data = np.array([[float(v) for v in l.split(",")] for l in body[1:] if l])
        self.columns = {n: data[:, i] for i, n in enumerate(self.names)}
        self.photo = {}
        for c in self.comments:
            if c.startswith("# photo rates"):
                for part in c.split(":", 1)[1].replace(";", ",").split(","):
                    if "=" in part:
                        k, v = part.split("=")
                        self.photo[k.strip()] = float(v.split()[0])

    def __getitem__(self, name):
        return self.columns[name]


def cooling_curve(onion, out_csv, nH=1.0, z=0.0, t_min=1e3, t_max=1e9, per_dex=100, sets=(),
                  uvb_file=None):
    """Runs `onion cooling-curve` and returns the Curve it wrote."""
    cmd = [onion, "cooling-curve", "--nH", repr(nH), "--z", repr(z), "--T-min", repr(t_min),
           "--T-max", repr(t_max), "--points-per-dex", repr(per_dex), "--out", out_csv]
    if uvb_file:
        cmd += ["--uvb", uvb_file]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)
    return Curve(out_csv)
