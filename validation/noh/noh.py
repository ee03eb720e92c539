"""Noh's (1987, J. Comput. Phys. 72, 78) spherical implosion, [initial] profile = "noh".

Cold gas of density 1 falls in at speed 1 onto the centre, gamma = 5/3, no gravity. The exact
solution (Noh 1987, section 5): a shock at r_s = t/3; behind it rho = ((gamma + 1)/(gamma -
1))^3 = 64, v = 0, u = 1/2; in front rho = (1 + t/r)^2, v = -1. At t = 0.6, N = 200 ... 3200
zones of equal width, with [scheme] energy_update = "compatible" and, for comparison,
"paper" (eq 14):
- compatible: the total energy is conserved to 1e-10 (it is exact up to round-off);
- compatible: the plateau density (mean over 0.08 < r < 0.16, clear of the wall heating at
  the centre and of the shock's spread) and the shock radius (where rho crosses 40, halfway
  from the 16 in front to the 64 behind) converge at first order in 1/N, as a captured shock
  must: the order of each doubling within 1 +/- 0.25 (measured 0.90-0.99), and their
  Richardson extrapolations from N = 1600 and 3200 (2 x_3200 - x_1600) within 0.5% of the
  exact values (measured 0.02% and 0.008%; from 400 and 800 the same extrapolation is 0.3% off,
  and the remainder falls at second order);
- paper: the energy error stays above 1e-3 at every N, and the extrapolated plateau is more
  than 1% off (measured +2.3%): eq (14) loses energy in the shock and converges to a wrong
  answer, the failure the compatible update removes.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402

args = ov.arguments(__doc__)
here = os.path.dirname(os.path.abspath(__file__))
toml = os.path.join(here, "noh.toml")
T, GAMMA = 0.6, 5.0 / 3.0
PLATEAU = ((GAMMA + 1) / (GAMMA - 1)) ** 3
SHOCK = T * (GAMMA - 1) / 2
sizes = [200, 400, 800, 1600, 3200]


def exact_density(r):
    return np.where(r < SHOCK, PLATEAU, (1.0 + T / r) ** 2)


def measure(folder):
    run = ov.Run(folder)
    g = run.snapshot(-1)
    r = 0.5 * (g["r"][1:] + g["r"][:-1])
    rho = g["rho"]
    plateau = float(np.mean(rho[(r > 0.08) & (r < 0.16)]))
    return {"r": r, "rho": rho, "plateau": plateau, "shock": ov.crossing_radius(r, rho, 40.0),
            "energy_error": run.summary["energy_error"], "steps": run.summary["steps"]}


results = ov.runs_per_update(args.onion, toml, args.out, sizes, measure)

c = ov.Checks("Noh's spherical implosion, gamma = 5/3, t = 0.6, N = 200 ... 3200")
print(f"  {'update':>10} {'N':>5} {'plateau':>9} {'shock':>9} {'energy err':>11} {'steps':>7}")
for (update, n), m in results.items():
    print(f"  {update:>10} {n:>5} {m['plateau']:>9.4f} {m['shock']:>9.5f} "
          f"{m['energy_error']:>11.3e} {m['steps']:>7}")


def extrapolated(update, what):
    return 2 * results[update, sizes[-1]][what] - results[update, sizes[-2]][what]


plateau_err = [abs(results["compatible", n]["plateau"] / PLATEAU - 1) for n in sizes]
shock_err = [abs(results["compatible", n]["shock"] / SHOCK - 1) for n in sizes]
ov.check_updates(c, results, sizes, {"plateau": plateau_err, "shock radius": shock_err}, 1e-3)
c.within("compatible: extrapolated plateau", extrapolated("compatible", "plateau"), PLATEAU, 0.005)
c.within("compatible: extrapolated shock radius", extrapolated("compatible", "shock"), SHOCK, 0.005)
paper_off = abs(extrapolated("paper", "plateau") / PLATEAU - 1)
c.true("paper: extrapolated plateau more than 1% off", paper_off > 0.01, f"{100 * paper_off:.2f}%")

fig, ax = plt.subplots(1, 2, figsize=(12, 4.8))
rr = np.linspace(1e-3, 0.4, 2000)
ov.density_panel(ax[0], results, sizes, rr, exact_density(rr), "exact (Noh 1987)",
                 f"density at t = {T}")
ax[0].set_ylim(0, 75)
for update, style in (("compatible", "o-"), ("paper", "s--")):
    pe = [abs(results[update, n]["plateau"] / PLATEAU - 1) for n in sizes]
    se = [abs(results[update, n]["shock"] / SHOCK - 1) for n in sizes]
    ee = [results[update, n]["energy_error"] for n in sizes]
    ax[1].loglog(sizes, pe, style, label=f"{update}: plateau")
    ax[1].loglog(sizes, se, style, mfc="none", label=f"{update}: shock radius")
    ax[1].loglog(sizes, ee, style, alpha=0.4, label=f"{update}: energy")
ax[1].set_xlabel("N")
ax[1].set_ylabel("relative error")
ax[1].set_title("errors against N")
ax[1].legend(fontsize=8)
fig.tight_layout()
figure = os.path.join(args.out, "noh.png")
fig.savefig(figure, dpi=110)
ov.finish(c, figure)
