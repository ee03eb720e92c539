"""§2.2: gas in equilibrium with a power-law UV background, J = J21 1e-21 (nu / nu_L)^-alpha.

Checks (J21 = 1, alpha = 1 unless said):
- the six photoionization and photoheating rates onion integrates (from the CSV header) against
  an independent quadrature here (scipy.integrate.quad of KWH eqs 29-31 with the Osterbrock
  1989 cross-sections, and with the Verner et al. 1996 fits), to 1e-6; for He with Osterbrock's
  fit, also against the closed form of the integrals;
- the thermal-equilibrium temperature T_eq (Gamma = Lambda), found from the sign change of the
  net rate on a grid of 400 temperatures per decade (interpolated linearly in log T; the grid
  error is below 1e-5), as a function of density from 1e-10 to 1e4 cm^-3:
  - at low density it tends to the limit where H and He are fully ionized and each
    photoionization is balanced by a recombination: T_eq solves
      alpha_H+(T) eps_HI / Gamma_HI + y alpha_He++(T) eps_HeII / Gamma_HeII
        = beta_H+(T) + y beta_He++(T) + ff(T) (1 + 4 y)
    (beta the recombination cooling coefficients, y = n_He / n_H), solved here with brentq; at
    n_H = 1e-10 cm^-3 the terms left out are below 1e-5 (they scale as n_e alpha / Gamma), so
    onion must agree to 1e-4;
  - there it does not depend on J21 (J21 = 0.1 and 10 agree with J21 = 1 to 1e-4);
  - it falls monotonically with density, as collisional cooling by neutral H takes over, to
    below 1e4 K at 1e4 cm^-3.
"""
import os
import sys

from scipy import integrate, optimize

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cooling_common as cc  # noqa: E402
from cooling_common import np, ov, EV, H_PLANCK  # noqa: E402
from onion_validation import plt  # noqa: E402

args = ov.arguments(__doc__)
X = 0.76
Y = (1 - X) / (4 * X)
E_TH = {"HI": 13.60, "HeI": 24.59, "HeII": 54.42}


def sigma_osterbrock(ion, e):
    x = e / E_TH[ion]
    if x < 1:
        return 0.0
    if ion == "HeI":
        return 7.83e-18 * (1.66 * x**-2.05 + (1 - 1.66) * x**-3.05)
    a0 = 6.30e-18 / (4.0 if ion == "HeII" else 1.0)
    if x - 1 < 1e-12:
        return a0
    eps = np.sqrt(x - 1)
    return a0 * x**-4 * np.exp(4 - 4 * np.arctan(eps) / eps) / -np.expm1(-2 * np.pi / eps)


VERNER = {"HI": (4.298e-1, 5.475e4, 3.288e1, 2.963, 0, 0, 0),
          "HeI": (1.361e1, 9.492e2, 1.469, 3.188, 2.039, 4.434e-1, 2.136),
          "HeII": (1.720, 1.369e4, 3.288e1, 2.963, 0, 0, 0)}


def sigma_verner(ion, e):
    if e < E_TH[ion]:
        return 0.0
    e0, s0, ya, p, yw, y0, y1 = VERNER[ion]
    x = e / e0 - y0
    y = np.sqrt(x * x + y1 * y1)
    return s0 * 1e-18 * ((x - 1) ** 2 + yw**2) * y ** (0.5 * p - 5.5) * (1 + np.sqrt(y / ya)) ** -p


def rates(sigma, j21=1.0, alpha=1.0):
    """KWH eqs 29-31 by quadrature in ln(nu) up to 1e4 thresholds."""
    out = {}
    for ion, e_th in E_TH.items():
        def j_over_hnu(lnx):  # 4 pi J / (h nu) dnu = 4 pi J / h d ln nu, nu = nu_th e^lnx
            e = e_th * np.exp(lnx)
            return 4 * np.pi * 1e-21 * j21 * (e / 13.60) ** -alpha / H_PLANCK * sigma(ion, e)
        g = integrate.quad(j_over_hnu, 0, np.log(1e4), epsabs=0, epsrel=1e-11, limit=400)[0]
        q = integrate.quad(lambda s: j_over_hnu(s) * (np.exp(s) - 1) * e_th * EV, 0, np.log(1e4),
                           epsabs=0, epsrel=1e-11, limit=400)[0]
        out[f"gamma_{ion}"], out[f"heat_{ion}"] = g, q
    return out


checks = ov.Checks("photoionization by a power-law UV background (§2.2)")
powerlaw = ["cooling.uvb=powerlaw", "cooling.j21=1", "cooling.alpha=1"]
for name, sigma in [("osterbrock", sigma_osterbrock), ("verner", sigma_verner)]:
    c = cc.cooling_curve(args.onion, os.path.join(args.out, f"rates_{name}.csv"), t_min=1e4,
                         t_max=1e5, per_dex=1, sets=powerlaw + [f"cooling.cross_sections={name}"])
    ref = rates(sigma)
    worst = max(abs(c.photo[k] / ref[k] - 1) for k in ref)
    print(f"  {name}: " + ", ".join(f"{k} = {c.photo[k]:.5g}" for k in ref))
    checks.less(f"{name}: max relative difference of the six rates from quadrature", worst, 1e-6)
    if name == "osterbrock":
        # He with a_T [beta x^-s + (1 - beta) x^-(s+1)]: Gamma = 4 pi J(nu_T) a_T / h
        # [beta / (alpha + s) + (1 - beta) / (alpha + s + 1)], alpha = 1.
        a, beta, s = 7.83e-18, 1.66, 2.05
        j_t = 1e-21 * (E_TH["HeI"] / 13.6) ** -1
        g = 4 * np.pi * j_t * a / H_PLANCK * (beta / (1 + s) + (1 - beta) / (2 + s))
        checks.within("osterbrock: Gamma_HeI against the closed form", c.photo["gamma_HeI"], g, 1e-8)
        mean = c.photo["heat_HI"] / c.photo["gamma_HI"] / EV
        print(f"  mean photoelectron energy from H: {mean:.4f} eV (13.6 / (alpha + 2) = 4.533 "
              f"for a nu^-3 cross-section)")


def t_eq_from(c):
    """The temperatures where the net rate changes sign from heating to cooling."""
    T, n = c["T"], c["net"]
    i = np.where((n[:-1] > 0) & (n[1:] <= 0))[0]
    lt = np.log10(T)
    return 10 ** (lt[i] + (lt[i + 1] - lt[i]) * n[i] / (n[i] - n[i + 1]))


densities = [1e-10, 1e-8, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1, 1e1, 1e2, 1e3, 1e4]
t_eq, curves = [], {}
for nH in densities:
    c = cc.cooling_curve(args.onion, os.path.join(args.out, f"teq_{nH:g}.csv"), nH=nH, t_min=5e3,
                         t_max=2e5, per_dex=400, sets=powerlaw)
    roots = t_eq_from(c)
    checks.true(f"n_H = {nH:g}: one thermal equilibrium between 5e3 and 2e5 K", len(roots) == 1,
                ", ".join(f"{r:.6g} K" for r in roots))
    t_eq.append(roots[0] if len(roots) else np.nan)
    curves[nH] = c
t_eq = np.array(t_eq)
for nH, t in zip(densities, t_eq):
    print(f"  T_eq(n_H = {nH:g} cm^-3) = {t:.6g} K")

# The low-density limit, from KWH Table 2 and the rates onion reported.
p = curves[1e-10].photo


def limit(T):
    sq, t3, t6 = np.sqrt(T), T / 1e3, T / 1e6
    shape = t3**-0.2 / (1 + t6**0.7)
    a_hp, a_hepp = 8.4e-11 / sq * shape, 3.36e-10 / sq * shape
    b_hp, b_hepp = 8.70e-27 * sq * shape, 3.48e-26 * sq * shape
    ff = 1.42e-27 * (1.1 + 0.34 * np.exp(-(5.5 - np.log10(T)) ** 2 / 3)) * sq
    heat = a_hp * p["heat_HI"] / p["gamma_HI"] + Y * a_hepp * p["heat_HeII"] / p["gamma_HeII"]
    return heat - (b_hp + Y * b_hepp + ff * (1 + 4 * Y))


t_limit = optimize.brentq(limit, 1e4, 1e6, xtol=1e-8)
print(f"  low-density limit: T_eq = {t_limit:.6g} K")
checks.within("T_eq at n_H = 1e-10 against the low-density limit", t_eq[0], t_limit, 1e-4)
for j21 in (0.1, 10.0):
    c = cc.cooling_curve(args.onion, os.path.join(args.out, f"teq_j{j21:g}.csv"), nH=1e-10,
                         t_min=5e4, t_max=1e5, per_dex=2000,
                         sets=["cooling.uvb=powerlaw", f"cooling.j21={j21}", "cooling.alpha=1"])
    checks.within(f"T_eq at n_H = 1e-10, J21 = {j21:g}, against J21 = 1", t_eq_from(c)[0], t_eq[0], 1e-4)
checks.true("T_eq falls monotonically with density", np.all(np.diff(t_eq) < 0),
            f"{t_eq[0]:.4g} K ... {t_eq[-1]:.4g} K")
checks.true("T_eq < 1e4 K at n_H = 1e4 cm^-3", t_eq[-1] < 1e4, f"{t_eq[-1]:.5g} K")

fig, axes = plt.subplots(1, 2, figsize=(12, 5))
ax = axes[0]
ax.semilogx(densities, t_eq, "ko-", label="onion, J21 = 1, alpha = 1")
ax.axhline(t_limit, color="C1", ls="--", label=f"low-density limit {t_limit:.0f} K")
ax.set_xlabel("$n_H$ [cm$^{-3}$]")
ax.set_ylabel("$T_{eq}$ [K] ($\\Gamma = \\Lambda$)")
ax.set_yscale("log")
ax.legend()
ax.set_title("thermal equilibrium with a power-law background")
ax = axes[1]
for nH, color in zip([1e-6, 1e-2, 1, 1e2], ["C0", "C1", "C2", "C3"]):
    c = curves[nH]
    ax.loglog(c["T"], c["cooling"], "-", color=color, label=f"$\\Lambda/n_H^2$, $n_H$ = {nH:g}")
    ax.loglog(c["T"], c["heating"], "--", color=color, label=f"$\\Gamma/n_H^2$, $n_H$ = {nH:g}")
ax.set_xlabel("T [K]")
ax.set_ylabel("rate / $n_H^2$ [erg cm$^3$ s$^{-1}$]")
ax.set_ylim(1e-26, 1e-21)
ax.legend(fontsize=7, ncol=2)
fig.tight_layout()
figure = os.path.join(args.out, "cooling_photoionization.png")
fig.savefig(figure, dpi=100)
ov.finish(checks, figure)
