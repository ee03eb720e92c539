"""§2.2: the ionization equilibrium of primordial gas against its analytic limits.

With no UV background (`onion cooling-curve`, 1e3 to 1e9 K):
- neutral at low temperature: x_HI > 1 - 1e-12 and mu = 1 / (X + (1 - X) / 4) = 1.2195 at
  1e3 K (the collisional ionization rate there is ~exp(-158), below 1e-60 of recombination);
- fully ionized at high temperature: x_HII and x_HeIII / y within 1e-6 of 1 at 1e9 K, and
  mu = 1 / (2X + 3(1 - X)/4) = 0.5882 (the neutral fraction there is alpha / Gamma_e ~ 1e-10);
- the two-level balance of hydrogen, x_HII / x_HI = Gamma_eH / alpha_H+ (KWH eq 33 with no
  photoionization: n_e cancels, so it holds at every T), from 1e4 to 1e6 K, to 1e-8 (the CSV
  carries 11 digits; below 1e-6 relative the ratio is cut off at 1e4 K by the digits of x_HII);
- the full equilibrium against an independent implementation (this script, from KWH Table 2
  and eqs 33-38 written out again): n_e / n_H to 1e-8 wherever it exceeds 1e-6.
With a power-law background (J21 = 1, alpha = 1) at n_H = 1e-6 cm^-3, where photoionization
dominates: x_HI = n_e alpha_H+ / Gamma_HI to 1e-3 from 1e4 to 3e4 K (the neglected terms,
(alpha + Gamma_e) n_e / Gamma_HI, are below 1e-4 there), and the same at 1e-2 cm^-3 must fail
(there they are not small), showing that the check has teeth.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cooling_common as cc  # noqa: E402
from cooling_common import np, ov  # noqa: E402
from onion_validation import plt  # noqa: E402

args = ov.arguments(__doc__)
X = 0.76
Y_HE = (1 - X) / (4 * X)


def kwh_rates(T):
    """KWH (1996) Table 2, written out independently of onion."""
    sq, t3, t5, t6 = np.sqrt(T), T / 1e3, T / 1e5, T / 1e6
    cen = 1 / (1 + np.sqrt(t5))
    return dict(
        a_hp=8.4e-11 / sq * t3**-0.2 / (1 + t6**0.7),
        a_hep=1.5e-10 * T**-0.6353,
        a_d=1.9e-3 * T**-1.5 * np.exp(-470000 / T) * (1 + 0.3 * np.exp(-94000 / T)),
        a_hepp=3.36e-10 / sq * t3**-0.2 / (1 + t6**0.7),
        g_h0=5.85e-11 * sq * np.exp(-157809.1 / T) * cen,
        g_he0=2.38e-11 * sq * np.exp(-285335.4 / T) * cen,
        g_hep=5.68e-12 * sq * np.exp(-631515.0 / T) * cen)


def collisional(T):
    """KWH eqs 33-37 with no photoionization (n_e cancels)."""
    k = kwh_rates(T)
    x_hi = k["a_hp"] / (k["a_hp"] + k["g_h0"])
    r1 = k["g_he0"] / (k["a_hep"] + k["a_d"])
    r2 = k["g_hep"] / k["a_hepp"]
    he_ii = Y_HE * r1 / (1 + r1 + r1 * r2)
    he_iii = Y_HE * r1 * r2 / (1 + r1 + r1 * r2)
    return x_hi, (1 - x_hi) + he_ii + 2 * he_iii


checks = ov.Checks("ionization equilibrium of primordial gas: limits and balances (§2.2)")
c = cc.cooling_curve(args.onion, os.path.join(args.out, "collisional.csv"), nH=1.0, t_min=1e3,
                     t_max=1e9, per_dex=100)
T = c["T"]
checks.less("1 - x_HI at 1e3 K", 1 - c["x_HI"][0], 1e-12)
checks.within("mu at 1e3 K vs 1 / (X + (1 - X)/4)", c["mu"][0], 1 / (X + (1 - X) / 4), 1e-9)
checks.less("1 - x_HII at 1e9 K", 1 - c["x_HII"][-1], 1e-6)
checks.less("1 - x_HeIII / y at 1e9 K", 1 - c["x_HeIII"][-1] / Y_HE, 1e-6)
checks.within("mu at 1e9 K vs 1 / (2X + 3(1 - X)/4)", c["mu"][-1], 1 / (2 * X + 3 * (1 - X) / 4), 1e-6)
band = (T >= 1e4) & (T <= 1e6)
k = kwh_rates(T[band])
ratio = c["x_HII"][band] / c["x_HI"][band] / (k["g_h0"] / k["a_hp"])
checks.less("max |x_HII / x_HI / (Gamma_eH / alpha_H+) - 1|, 1e4-1e6 K", np.max(np.abs(ratio - 1)), 1e-8)
x_hi_py, x_e_py = collisional(T)
sel = x_e_py > 1e-6
err_e = np.max(np.abs(c["x_e"][sel] / x_e_py[sel] - 1))
checks.less("max |x_e / x_e(independent) - 1| where x_e > 1e-6", err_e, 1e-8)
print(f"  n_e/n_H against the independent implementation: {err_e:.3g} over {sel.sum()} temperatures")

# Photoionization equilibrium at low density.
curves = {}
for nH in (1e-6, 1e-2):
    curves[nH] = cc.cooling_curve(args.onion, os.path.join(args.out, f"photo_{nH:g}.csv"), nH=nH,
                                  t_min=1e3, t_max=1e9, per_dex=100,
                                  sets=["cooling.uvb=powerlaw", "cooling.j21=1", "cooling.alpha=1"])
for nH, p in curves.items():
    Tp = p["T"]
    band = (Tp >= 1e4) & (Tp <= 3e4)
    k = kwh_rates(Tp[band])
    approx = p["x_e"][band] * nH * k["a_hp"] / p.photo["gamma_HI"]
    err = np.max(np.abs(p["x_HI"][band] / approx - 1))
    neglected = np.max((k["a_hp"] + k["g_h0"]) * p["x_e"][band] * nH / p.photo["gamma_HI"])
    print(f"  n_H = {nH:g}: x_HI vs n_e alpha / Gamma_HI off by {err:.3g} "
          f"(neglected terms up to {neglected:.3g}), Gamma_HI = {p.photo['gamma_HI']:.4g} s^-1")
    if nH < 1e-3:
        checks.less(f"n_H = {nH:g}: max |x_HI / (n_e alpha / Gamma_HI) - 1|, 1e4-3e4 K", err, 1e-3)
        checks.less(f"n_H = {nH:g}: the neglected terms (alpha + Gamma_e) n_e / Gamma_HI", neglected, 1e-4)
    else:
        checks.true(f"n_H = {nH:g}: the approximation fails where its terms are not small",
                    err > 1e-3, f"off by {err:.3g}")

fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
ax = axes[0]
for key, name in [("x_HI", "H"), ("x_HII", "H$^+$"), ("x_HeI", "He"), ("x_HeII", "He$^+$"), ("x_HeIII", "He$^{++}$"), ("x_e", "e")]:
    ax.loglog(T, c[key], label=name)
ax.loglog(T, x_hi_py, "k:", lw=2, label="H (independent)")
ax.loglog(T, x_e_py, "k--", lw=1, label="e (independent)")
ax.set_title("collisional equilibrium (no UV background)")
ax.set_xlabel("T [K]")
ax.set_ylabel("$n_X / n_H$")
ax.set_ylim(1e-8, 2)
ax.legend(fontsize=8)
ax = axes[1]
for (nH, p), style in zip(curves.items(), ["-", "--"]):
    for key, color in [("x_HI", "C0"), ("x_HeII", "C3"), ("x_HeIII", "C4"), ("x_e", "C5")]:
        ax.loglog(p["T"], p[key], style, color=color, label=f"{key[2:]}, $n_H$ = {nH:g}")
    k = kwh_rates(p["T"])
    ax.loglog(p["T"], p["x_e"] * nH * k["a_hp"] / p.photo["gamma_HI"], ":", color="k", lw=1.5,
              label=r"$n_e \alpha_{H^+} / \Gamma_{HI}$" if nH < 1e-3 else None)
ax.set_title("with J21 = 1, alpha = 1 (power law)")
ax.set_xlabel("T [K]")
ax.legend(fontsize=7, ncol=2)
fig.tight_layout()
figure = os.path.join(args.out, "cooling_equilibrium.png")
fig.savefig(figure, dpi=100)
ov.finish(checks, figure)
