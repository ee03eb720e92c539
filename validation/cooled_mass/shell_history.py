"""The history of one gas shell of an onion run: r, v, T, n_H, mean interior n_H, t_cool, t_dyn.

Usable as a module (validation/cooled_mass/shells.py draws Figs 8-10 with it) and from the
command line:

    python3 validation/cooled_mass/shell_history.py RUN_DIR --mass 3.2 --onion build/default/onion

prints a CSV with one row per snapshot while the shell is in the run (a frozen shell leaves
the arrays, §2.4). The shell is the zone whose outer edge encloses `mass` (code mass; M_f in
cosmic units) at the first snapshot, followed by its id. t_cool = rho u / |Gamma - Lambda| at
the shell's own density and temperature, from onion's cooling curve (collisional
equilibrium, no UV background: Lambda / n_H^2 depends on T alone); t_dyn =
(3 pi / (16 G rhobar))^(1/2) with rhobar the mean density inside the shell's outer edge,
which is eq (19) without c_d, the dynamical time onion's freezing compares t_cool with.
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from onion_validation import code_unit  # noqa: E402

G_CGS = 6.6743e-8
M_P = 1.67262192e-24
K_B = 1.380649e-16
KPC = 3.0856775814913673e21


class CoolingCurve:
    """Lambda_net / n_H^2 and mu against T from `onion cooling-curve` (n_H = 1, no UV background)."""

    def __init__(self, onion):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "curve.csv")
            subprocess.run([onion, "cooling-curve", "--T-min", "10", "--T-max", "1e9", "--out", path],
                           check=True, capture_output=True)
            with open(path) as f:
                rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
        self.log_t = np.log10([float(r["T"]) for r in rows])
        self.net = np.array([float(r["net"]) for r in rows])
        self.mu = np.array([float(r["mu"]) for r in rows])
        self.hydrogen_fraction = 0.76

    def t_cool(self, rho_cgs, u_cgs, temperature):
        """rho u / |net| in s; infinite where the gas neither cools nor heats."""
        n_h = self.hydrogen_fraction * rho_cgs / M_P
        net = np.interp(np.log10(np.maximum(temperature, 10.0)), self.log_t, self.net) * n_h * n_h
        out = np.full(np.shape(net), np.inf)
        np.divide(rho_cgs * u_cgs, np.abs(net), out=out, where=net != 0.0)
        return out


def t_dyn(rho_mean_cgs):
    """(3 pi / (16 G rhobar))^(1/2), s: eq (19) without c_d, with rhobar = 3 m / (4 pi r^3)."""
    return np.sqrt(3.0 * np.pi / (16.0 * G_CGS * rho_mean_cgs))


class ShellHistory:
    """Arrays over snapshots (while the shell is in the run) of one shell, in cgs and K, plus
    the shell's events from /shells (t_shock, t_cool, t_frozen in code time)."""

    def __init__(self, folder, mass, curve):
        import json
        with open(os.path.join(folder, "summary.json")) as f:
            summary = json.load(f)
        with h5py.File(os.path.join(folder, "run.h5"), "r") as f:
            names = sorted(f["snapshots"].keys())
            first = f["snapshots"][names[0]]["gas"]
            units = {k: code_unit(first[k].attrs["units"]) for k in ("r", "v", "rho", "u", "m")}
            edge = int(np.argmin(np.abs(first["m"][()] - mass)))
            self.zone = int(first["id"][()][edge - 1])
            self.mass = float(first["m"][()][edge])
            rows = []
            for n in names:
                g = f["snapshots"][n]["gas"]
                ids = g["id"][()]
                j = np.searchsorted(ids, self.zone)
                if j >= len(ids) or ids[j] != self.zone:
                    break  # frozen: the zone has left the arrays
                s = f["snapshots"][n]
                rows.append((s.attrs["t"], g["r"][j + 1], g["v"][j + 1], g["rho"][j], g["u"][j],
                             g["T"][j], g["m"][j + 1]))
            ev = f["shells"]
            self.t_shock = float(ev["t_shock"][self.zone])
            self.t_cooled = float(ev["t_cool"][self.zone])
            self.t_frozen = float(ev["t_frozen"][self.zone])
        a = np.array(rows)
        self.t = a[:, 0]  # code time: t / t0 in cosmic units
        self.r = a[:, 1] * units["r"]
        self.v = a[:, 2] * units["v"]
        self.rho = a[:, 3] * units["rho"]
        self.u = a[:, 4] * units["u"]
        self.T = a[:, 5]
        m = a[:, 6] * units["m"]
        self.rho_mean = 3.0 * m / (4.0 * np.pi * self.r**3)
        self.n_h = curve.hydrogen_fraction * self.rho / M_P
        self.n_h_mean = curve.hydrogen_fraction * self.rho_mean / M_P
        self.t_cool = curve.t_cool(self.rho, self.u, self.T)
        self.t_dyn = t_dyn(self.rho_mean)
        self.r_f = summary["cosmology"]["filter_radius_kpc"] * KPC
        self.t0_s = summary["cosmology"]["t0_yr"] * 3.15576e7
        self.mass_msun = self.mass * summary["shell_masses"]["unit_msun"]

    def columns(self):
        return {"t_over_t0": self.t, "r_over_Rf": self.r / self.r_f, "v_cm_s": self.v, "T_K": self.T,
                "n_H": self.n_h, "n_H_mean": self.n_h_mean, "t_cool_s": self.t_cool,
                "t_dyn_s": self.t_dyn, "t_cool_over_t_dyn": self.t_cool / self.t_dyn}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run", help="run folder (with run.h5 and summary.json)")
    p.add_argument("--mass", type=float, required=True, help="interior mass of the shell, code mass")
    p.add_argument("--onion", required=True, help="the onion executable (for the cooling curve)")
    a = p.parse_args()
    h = ShellHistory(a.run, a.mass, CoolingCurve(a.onion))
    cols = h.columns()
    w = csv.writer(sys.stdout)
    print(f"# zone {h.zone}, interior mass {h.mass:.6g} code = {h.mass_msun:.4g} M_sun; "
          f"t_shock {h.t_shock:.6g}, t_cooled {h.t_cooled:.6g}, t_frozen {h.t_frozen:.6g} (code time)")
    w.writerow(cols.keys())
    for row in zip(*cols.values()):
        w.writerow(f"{x:.8g}" for x in row)


if __name__ == "__main__":
    main()
