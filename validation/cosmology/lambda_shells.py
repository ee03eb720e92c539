"""Cold shells in Lambda-CDM: the cosmological constant's pull against the exact orbits.

A dark-matter-only peak run in Planck 2018 Lambda-CDM (`[cosmology] model = "lcdm"`, M_f = 1e12,
z_c = 0.5, 200 dark shells, an absorbing centre, the compatible update), from z_i to z = 0.
Before shells cross, each shell's interior mass M is fixed (an absorbing centre keeps the
mass of the shells it takes inside), so each moves on the exact radial orbit of
  d^2 r / dt^2 = -G M / r^2 + (Lambda / 3) r,   Lambda / 3 = Omega_Lambda H0^2,
whose energy E = v^2 / 2 - M / r - Lambda r^2 / 6 is constant. Independently of onion's
integrator:
- the turnaround radius solves M / r + Lambda r^2 / 6 = -E (the smallest root above the
  start);
- the turnaround time is t_i + integral_r0^r_ta dr / (2 (E + M / r + Lambda r^2 / 6))^(1/2)
  (scipy's quad, with r = r_ta - s^2 taking out the root singularity).
onion's turnaround of each shell that turns around before z = 0 is the top of a parabola
through the three snapshots around its largest radius (snapshots every 5e-4 t0).

Checks (second-order convergence to the exact orbits, rather than a tolerance picked from one
run): the median relative errors of r_ta and of t_ta - t_i fall by 3 to 5.5 from c_dyn = 0.01
(the default) to 0.005 (second order: 4; the parabola's own error, by halving the snapshot
spacing, is below 1e-6); the Richardson extrapolation (4 x_fine - x_coarse) / 3 of each shell's
r_ta and t_ta is at least 5 times closer to the exact value than the fine run, in the median;
the largest error at 0.005 stays below 2e-3, against the Lambda term's own effect on r_ta of
up to 15% (the same orbits without it), which must exceed it 20 times. 28 of the 200 shells
turn around before z = 0 (at least 20 must). The energy error is not checked: the shells
absorbed at the centre take their kinetic energy into the core by design (§3.3).
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402

from scipy.integrate import quad  # noqa: E402
from scipy.optimize import brentq  # noqa: E402

args = ov.arguments(__doc__)
toml = os.path.join(ov.ROOT, "examples", "peak_adiabatic.toml")
KM, MPC = 1e5, 3.0856775814913673e24
H0, OM = 67.66, 0.3111
OL = 1.0 - OM


def run(c_dyn):
    folder = ov.run(args.onion, toml, os.path.join(args.out, f"c_dyn_{c_dyn}"),
                    ["cosmology.model=lcdm", "initial.n_shells=0", "cosmology.omega_b=0",
                     "dark.n_shells=200", "dark.centre=absorb", "dark.r_c=0.002", "peak.z_c=0.5",
                     "scheme.energy_update=compatible", f"scheme.c_dyn={c_dyn}",
                     "output.snapshot_every=5e-4", "output.history_every=1"])
    return ov.Run(folder)


def tracks(r):
    """Per shell id: times, radii, and the interior mass and velocity at the start."""
    times, radii = [], {}
    first = None
    for k in range(len(r.snapshot_names)):
        snap = r.snapshot(k, "dark")
        times.append(r.times[k])
        if first is None:
            first = snap
        for i, rad in zip(snap["id"].astype(int), snap["r"]):
            radii.setdefault(i, {})[k] = rad
    return np.array(times), radii, first


def exact_turnaround(r0, v0, m, lam, t0):
    """lam = Lambda / 3: the orbit's potential is -m / r - lam r^2 / 2."""
    energy = 0.5 * v0 * v0 - m / r0 - 0.5 * lam * r0 * r0
    phi = lambda r: m / r + 0.5 * lam * r * r + energy  # noqa: E731  (v^2 / 2)
    hi = r0
    while phi(hi) > 0.0:
        hi *= 1.5
        if hi > 1e6 * r0:
            return None  # bound by Lambda: never turns around
    r_ta = brentq(phi, r0, hi, xtol=1e-15 * r0, rtol=1e-15)
    # t = integral dr / sqrt(2 phi); r = r_ta - s^2, dr = -2 s ds
    s0 = np.sqrt(r_ta - r0)
    integrand = lambda s: 2.0 * s / np.sqrt(2.0 * max(phi(r_ta - s * s), 0.0)) if s > 0 else \
        2.0 / np.sqrt(2.0 * (m / r_ta ** 2 - lam * r_ta))  # noqa: E731
    t, _ = quad(integrand, 0.0, s0, epsabs=0.0, epsrel=1e-12, limit=200)
    return r_ta, t0 + t


def parabola_top(t, r):
    a, b, c = np.polyfit(t - t[1], r, 2)
    tt = -b / (2 * a)
    return c - b * b / (4 * a), t[1] + tt


results = {}
for c_dyn in (0.01, 0.005):
    r = run(c_dyn)
    summary = r.summary
    lam = OL * (H0 * KM / MPC * summary["code_units"]["time_s"]) ** 2
    times, radii, first = tracks(r)
    t_i = times[0]
    errs_r, errs_t, effect, m_frac, ids = [], [], [], [], []
    for j, i in enumerate(first["id"].astype(int)):
        track = radii[i]
        ks = sorted(track)
        rs = np.array([track[k] for k in ks])
        top = int(np.argmax(rs))
        if top == 0 or top >= len(rs) - 1 or ks[top + 1] != ks[top] + 1 or ks[top - 1] != ks[top] - 1:
            continue  # not turned around by z = 0, or absorbed around it
        m = first["m_int"][j]
        ex = exact_turnaround(first["r"][j], first["v"][j], m, lam, t_i)
        no_lambda = exact_turnaround(first["r"][j], first["v"][j], m, 0.0, t_i)
        if ex is None:
            continue
        r_ta, t_ta = parabola_top(times[[ks[top - 1], ks[top], ks[top + 1]]], rs[top - 1:top + 2])
        errs_r.append(r_ta / ex[0] - 1)
        errs_t.append((t_ta - t_i) / (ex[1] - t_i) - 1)
        ids.append(i)
        effect.append(abs(no_lambda[0] / ex[0] - 1))
        m_frac.append(j / len(first["id"]))
    results[c_dyn] = dict(r=np.abs(errs_r), t=np.abs(errs_t), signed_r=np.array(errs_r),
                          signed_t=np.array(errs_t), effect=np.array(effect), x=np.array(m_frac),
                          ids=ids, energy=summary["energy_error"], n=len(errs_r))
    print(f"c_dyn {c_dyn}: {len(errs_r)} shells turned around; |r_ta error| median "
          f"{np.median(np.abs(errs_r)):.2e} max {np.max(np.abs(errs_r)):.2e}; |t_ta error| median "
          f"{np.median(np.abs(errs_t)):.2e} max {np.max(np.abs(errs_t)):.2e}; Lambda's effect on r_ta "
          f"up to {np.max(effect):.2e}; energy error {summary['energy_error']:.2e}, "
          f"{summary['steps']} steps")

fine, coarse = results[0.005], results[0.01]
common = [k for k, i in enumerate(fine["ids"]) if i in coarse["ids"]]
pick = [coarse["ids"].index(fine["ids"][k]) for k in common]
extrapolated = {q: np.abs((4 * fine["signed_" + q][common] - coarse["signed_" + q][pick]) / 3)
                for q in ("r", "t")}
ratio = {q: np.median(coarse[q]) / np.median(fine[q]) for q in ("r", "t")}
gain = {q: np.median(fine[q][common]) / np.median(extrapolated[q]) for q in ("r", "t")}
print(f"error ratios 0.01 / 0.005: r_ta {ratio['r']:.2f}, t_ta {ratio['t']:.2f}; Richardson "
      f"extrapolation: median |error| r_ta {np.median(extrapolated['r']):.2e}, "
      f"t_ta {np.median(extrapolated['t']):.2e}")
c = ov.Checks("Cold shells in Lambda-CDM against their exact orbits with the cosmological constant")
c.true("at least 20 shells turn around before z = 0", fine["n"] >= 20, f"{fine['n']}")
for q, name in (("r", "r_ta"), ("t", "t_ta - t_i")):
    c.true(f"{name}: median error falls by 3 to 5.5 from c_dyn 0.01 to 0.005 (second order)",
           3.0 <= ratio[q] <= 5.5, f"{ratio[q]:.3g}")
    c.true(f"{name}: Richardson extrapolation at least 5 times closer to the exact orbit",
           gain[q] >= 5.0, f"{gain[q]:.3g}")
    c.less(f"{name}: largest relative error at c_dyn 0.005", np.max(fine[q]), 2e-3)
c.true("the Lambda term's effect on r_ta exceeds 20 times onion's largest error",
       np.max(fine["effect"]) > 20 * np.max(fine["r"]),
       f"{np.max(fine['effect']):.3g} against {np.max(fine['r']):.3g}")

fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
for c_dyn, res in results.items():
    ax[0].semilogy(res["x"], res["r"] + 1e-16, "o", ms=3, label=f"r_ta error, c_dyn = {c_dyn}")
    ax[1].semilogy(res["x"], res["t"] + 1e-16, "o", ms=3, label=f"t_ta error, c_dyn = {c_dyn}")
ax[0].semilogy(fine["x"], fine["effect"], "k-", lw=1, label="r_ta without Lambda (the term's effect)")
for a in ax:
    a.set_xlabel("shell index / N_d (mass coordinate)")
    a.set_ylabel("|relative difference|")
    a.legend(fontsize=8)
ax[0].set_title("turnaround radius against the exact orbit")
ax[1].set_title("turnaround time (since t_i) against the exact orbit")
fig.tight_layout()
path = os.path.join(args.out, "lambda_shells.png")
fig.savefig(path, dpi=90)
ov.finish(c, path)
