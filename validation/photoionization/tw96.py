"""The photoionization study of issue 23 (Thoul & Weinberg 1996, "TW96"), pure fluid at z_c = 2.

Runs (or, with --reuse, reads) the sweeps tw96_zc2.toml (no background, and the power law
J21 = 1, alpha = 1 up to z_reion = 6) and tw96_zc2_heating.toml (the background's heating
alone, uvb_effect = "heating"). It draws M_c(with) / M_c(without) against V_c, with V_c from
the run without a background at z_c (summary.json virial.collapse), and prints the V_c at which
the background suppresses cooling entirely (the largest V_c with M_c(with) < 1% of
M_c(without)), halves it (the ratio crosses 0.5, interpolated in ln V_c), and stops mattering
(the smallest V_c above which the ratio stays within 20% of 1: at N_g = 200 M_c itself
varies by 10-15% between neighbouring masses without a background).

Not yet a pass/fail validation: N_g = 200 and no resolution study (docs/photoionization.md).
usage: tw96.py --onion ONION --out DIR [--reuse]
"""
import argparse
import csv
import os
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
p = argparse.ArgumentParser()
p.add_argument("--onion", required=True)
p.add_argument("--out", required=True)
p.add_argument("--reuse", action="store_true", help="read the sweeps' results.csv if present")
args = p.parse_args()


def sweep(name):
    out = os.path.join(args.out, name)
    results = os.path.join(out, "results.csv")
    if not (args.reuse and os.path.exists(results)):
        subprocess.run([args.onion, "sweep", os.path.join(here, name + ".toml"), "--out", out,
                        "--quiet"], check=True)
    return list(csv.DictReader(open(results)))


def by_mass(rows, **match):
    out = {}
    for r in rows:
        if all(r[k] == v for k, v in match.items()):
            out[float(r["peak.filter_mass"])] = r
    return out


main = sweep("tw96_zc2")
heating = by_mass(sweep("tw96_zc2_heating"))
none, both = by_mass(main, **{"cooling.uvb": "none"}), by_mass(main, **{"cooling.uvb": "powerlaw"})
masses = sorted(m for m in none if none[m]["status"] == "ok" and float(none[m]["M_c"]) > 0.0)
v_c = np.array([float(none[m]["V_c_collapse_km_s"]) for m in masses])
m_c0 = np.array([float(none[m]["M_c"]) for m in masses])
ratio = {label: np.array([float(rows[m]["M_c"]) for m in masses]) / m_c0
         for label, rows in (("both", both), ("heating alone", heating))}


def thresholds(r):
    suppressed = v_c[r < 0.01].max() if np.any(r < 0.01) else float("nan")
    above = np.where((r[:-1] < 0.5) & (r[1:] >= 0.5))[0]
    halved = float("nan")
    if len(above):
        k = above[0]
        s = (0.5 - r[k]) / (r[k + 1] - r[k])
        halved = float(np.exp(np.log(v_c[k]) + s * (np.log(v_c[k + 1]) - np.log(v_c[k]))))
    outside = np.where(np.abs(r - 1.0) > 0.2)[0]
    stops = v_c[outside.max() + 1] if len(outside) and outside.max() + 1 < len(v_c) else float("nan")
    return suppressed, halved, stops


print("M_f (M_sun)  V_c (km/s)  M_c none  ratio both  ratio heating")
for k, m in enumerate(masses):
    print(f"{m:10.3g}  {v_c[k]:9.1f}  {m_c0[k]:8.3f}  {ratio['both'][k]:10.3f}  "
          f"{ratio['heating alone'][k]:12.3f}")
for label, r in ratio.items():
    s, h, n = thresholds(r)
    print(f"{label}: suppressed up to V_c = {s:.1f} km/s, halved at {h:.1f}, no effect above {n:.1f}"
          f" (TW96, both: ~30, ~50, ~75)")

fig, ax = plt.subplots(figsize=(7, 4.5))
for label, r in ratio.items():
    ax.semilogx(v_c, r, "o-", ms=4, label=f"{label} (onion, N_g = 200)")
for v, text in ((30, "TW96: suppressed below"), (50, "substantially reduced up to"),
                (75, "no effect above")):
    ax.axvline(v, color="grey", lw=0.8, ls="--")
    ax.text(v * 1.02, 0.05 if v == 30 else (0.35 if v == 50 else 0.65), text, fontsize=7,
            rotation=90, color="grey")
ax.set_xlabel("V_c at z_c = 2 without a background (km/s)")
ax.set_ylabel("M_c(with background) / M_c(without)")
ax.set_ylim(-0.05, 1.3)
ax.set_title("Cooled mass at z = 0 with a UV background (J21 = 1, alpha = 1)", fontsize=10)
ax.legend(fontsize=8)
fig.tight_layout()
path = os.path.join(args.out, "tw96.png")
fig.savefig(path, dpi=90)
print("figure:", path)
