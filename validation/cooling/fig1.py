"""§2.2, Fig 1: the cooling curve of primordial gas in collisional equilibrium.

Runs `onion cooling-curve` (no UV background, n_H = 1 cm^-3; Lambda / n_H^2 does not depend on
n_H except for the He excitation of Cen 1992, which scales as n_H and is switched on here only
to draw its curve) and checks the features the paper describes:

- collisional excitation of H and He+ dominates between 1e4 and 10^5.5 K, bremsstrahlung
  above: the paper's 10^5.5 K must lie in the transition, between the temperature where
  excitation falls below half of the total and the one where bremsstrahlung overtakes it;
  excitation must be more than half of the total from 10^4.1 to 10^5.3 K (the paper's "between
  1e4 and 10^5.5" at its half-decade precision) and bremsstrahlung more than half from 10^6 to
  1e8 K;
- no cooling below 1e4 K: Lambda(T < 1e4 K) below 1e-4 of the peak, rising by more than three
  decades between 1e4 and 10^4.2 K;
- the total is the sum of the processes (1e-12).

and against a published cooling curve of the same gas: the collisional-ionization-equilibrium
curve of Wiersma, Schaye & Smith (2009, MNRAS 393, 99; CLOUDY 07.02, n_He/n_H = 0.0787, their
file z_collis.txt). The rate sets differ (Black 1981 / Cen 1992 against CLOUDY's atomic data;
Cen's factor (1 + sqrt(T/1e5))^-1 and KWH's Gaunt factor in particular), by tens of per cent
where they are known to: the peaks, the minima and the bremsstrahlung level must agree within
a factor of 1.5 in value, and in temperature within 0.05 dex (the peaks) or 0.15 dex (the
minima, which are flat).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cooling_common as cc  # noqa: E402
from cooling_common import np, ov  # noqa: E402
from onion_validation import plt  # noqa: E402

args = ov.arguments(__doc__)
c = cc.cooling_curve(args.onion, os.path.join(args.out, "fig1.csv"), nH=1.0, t_min=10**3.5,
                     t_max=1e9, per_dex=200, sets=["cooling.he_excitation=true"])
T, L = c["T"], c["cooling"]
lt = np.log10(T)
processes = ["ci_HI", "ci_HeI", "ci_HeII", "rec_HII", "rec_HeII", "rec_HeIII", "diel_HeII",
             "ex_HI", "ex_HeI", "ex_HeII", "ff"]
excitation = c["ex_HI"] + c["ex_HeII"]
checks = ov.Checks("primordial cooling curve in collisional equilibrium (§2.2, Fig 1)")

total = sum(c[p] for p in processes)
# (the CSV carries 11 significant digits)
checks.less("max |total - sum of processes| / total", np.max(np.abs(total / L - 1)), 1e-9)

# Where each regime holds.
hot = lt > 4.5
below_half = lt[hot & (excitation < 0.5 * L)].min()  # excitation falls below half
ff_over = lt[hot & (c["ff"] > excitation)].min()      # bremsstrahlung overtakes excitation
print(f"  excitation of H + He+ below half of the total from 10^{below_half:.3f} K; "
      f"bremsstrahlung above excitation from 10^{ff_over:.3f} K")
checks.true("the paper's 10^5.5 K lies in the transition from excitation to bremsstrahlung",
            below_half <= 5.5 <= ff_over, f"[10^{below_half:.3f}, 10^{ff_over:.3f}] K")
band = (lt >= 4.1) & (lt <= 5.3)
share = np.min(excitation[band] / L[band])
checks.true("H + He+ excitation more than half of the total over 10^4.1-10^5.3 K", share > 0.5,
            f"smallest share {share:.3f}")
band = (lt >= 6.0) & (lt <= 8.0)
share = np.min(c["ff"][band] / L[band])
checks.true("bremsstrahlung more than half of the total over 1e6-1e8 K", share > 0.5,
            f"smallest share {share:.3f}")

peak = np.argmax(L)
cold = lt < 4.0
checks.less("max Lambda(T < 1e4 K) / peak", np.max(L[cold]) / L[peak], 1e-4)
rise = L[np.argmin(np.abs(lt - 4.2))] / L[np.argmin(np.abs(lt - 4.0))]
checks.true("Lambda rises by more than 1e3 from 1e4 to 10^4.2 K", rise > 1e3, f"x {rise:.3g}")

# Features against Wiersma et al. (2009), Lambda / n_H^2 in erg cm^3 s^-1 (their table).
# The peaks are sharp and their temperatures agree to 0.05 dex; the minima are flat (Lambda
# changes by a few per cent over +-0.1 dex about them), so their location is checked to 0.15.
wiersma = {  # name: (T, Lambda), the range in which to look for ours, extremum, dex tolerance
    "H peak": (1.8519e4, 1.3073e-22, (4.1, 4.5), np.argmax, 0.05),
    "minimum between the peaks": (4.8454e4, 2.6901e-23, (4.5, 4.85), np.argmin, 0.15),
    "He+ peak": (8.3951e4, 8.6150e-23, (4.85, 5.2), np.argmax, 0.05),
    "minimum near 1e6 K": (1.1960e6, 5.1932e-24, (5.6, 6.5), np.argmin, 0.15),
}
print("  feature: onion (T, Lambda/n_H^2) vs Wiersma et al. 2009 (CLOUDY)")
for name, (tw, lw, (lo, hi), pick, dex) in wiersma.items():
    sel = np.where((lt >= lo) & (lt <= hi))[0]
    k = sel[pick(L[sel])]
    print(f"  {name}: 10^{lt[k]:.3f} K, {L[k]:.4g}  vs  10^{np.log10(tw):.3f} K, {lw:.4g}  "
          f"(ratio {L[k] / lw:.3f})")
    checks.less(f"{name}: |log T - log T_Wiersma| (dex)", abs(lt[k] - np.log10(tw)), dex)
    checks.less(f"{name}: max(ratio, 1/ratio) of Lambda", max(L[k] / lw, lw / L[k]), 1.5)
k = np.argmin(np.abs(T - 1.0167e8))
checks.less("bremsstrahlung at 1e8 K: max(ratio, 1/ratio) against Wiersma's 2.6216e-23",
            max(L[k] / 2.6216e-23, 2.6216e-23 / L[k]), 1.5)
print(f"  at 1e8 K: {L[k]:.4g} vs 2.6216e-23 (ratio {L[k] / 2.6216e-23:.3f})")

# The figure, in the style of Fig 1: total thick solid, collisional ionization dotted,
# recombination long-dashed, collisional excitation short-dashed, bremsstrahlung thin solid.
fig, (ax, ab) = plt.subplots(2, 1, figsize=(7.5, 9), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
ax.loglog(T, L, "k-", lw=2.5, label="total")


def label(y, t_label, text, factor=1.3):
    i = np.argmin(np.abs(T - t_label))
    ax.text(T[i], y[i] * factor, text, fontsize=7, ha="center")


for key, name, at, f in [("ci_HI", "H", 2.3e4, 1.3), ("ci_HeI", "He", 7.6e4, 0.45),
                         ("ci_HeII", "He$^+$", 1.6e5, 1.3)]:
    ax.loglog(T, c[key], "k:", lw=1)
    label(c[key], at, f"ion. {name}", f)
rec = [("H", c["rec_HII"], 3e6, 1.3), ("He", c["rec_HeII"] + c["diel_HeII"], 1.7e5, 0.5),
       ("He$^+$", c["rec_HeIII"], 1e7, 1.3)]
for name, y, at, f in rec:
    ax.loglog(T, y, "k--", lw=1, dashes=(8, 4))
    label(y, at, f"rec. {name}", f)
# He excitation (n_e^2 n_He+, Cen 1992) grows as n_H: drawn for n_H = 1e4 cm^-3.
for key, name, scale, at, f in [("ex_HI", "H", 1.0, 1.91e4, 1.5),
                                ("ex_HeI", "He ($n_H$ = 10$^4$ cm$^{-3}$)", 1e4, 3.2e4, 0.4),
                                ("ex_HeII", "He$^+$", 1.0, 1.3e5, 1.3)]:
    ax.loglog(T, scale * c[key], "k--", lw=1, dashes=(3, 2))
    label(scale * c[key], at, f"exc. {name}", f)
ax.loglog(T, c["ff"], "k-", lw=0.8)
label(c["ff"], 3e7, "bremsstrahlung", 0.55)
tw = [v[0] for v in wiersma.values()] + [1.0167e8]
lw = [v[1] for v in wiersma.values()] + [2.6216e-23]
ax.loglog(tw, lw, "o", mfc="none", mec="tab:red", label="Wiersma et al. 2009 (CLOUDY), features")
ax.set_xlim(10**3.8, 1e8)
ax.set_ylim(1e-26, 1e-21)
ax.set_ylabel(r"$\Lambda / n_H^2$  [erg cm$^3$ s$^{-1}$]")
ax.axvspan(10**below_half, 10**ff_over, color="0.9", zorder=0,
           label="excitation -> bremsstrahlung (paper: 10$^{5.5}$ K)")
ax.legend(loc="upper right", fontsize=8)
ax.set_title("Cooling of primordial gas ($X$ = 0.76) in collisional equilibrium (TW95 Fig 1)", fontsize=10)
for key, name in [("x_HI", "H"), ("x_HII", "H$^+$"), ("x_HeI", "He"), ("x_HeII", "He$^+$"), ("x_HeIII", "He$^{++}$"), ("x_e", "e")]:
    ab.loglog(T, c[key], label=name)
ab.plot(T, c["mu"], "k-", lw=2, label=r"$\mu$")
ab.set_ylim(1e-4, 2)
ab.set_xlabel("T [K]")
ab.set_ylabel(r"$n_X / n_H$, $\mu$")
ab.legend(fontsize=8, ncol=4, loc="lower left")
fig.tight_layout()
figure = os.path.join(args.out, "cooling_fig1.png")
fig.savefig(figure, dpi=110)
ov.finish(checks, figure)
