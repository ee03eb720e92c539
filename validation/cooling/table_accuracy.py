"""The cooling table against the direct evaluation, through `onion cooling-curve` (whose
*_table columns are the table's answer at the same rho and u as the direct columns).

Dense grids, 300 temperatures per decade from 10 K to 1e9 K (so every table cell, the 1e4 K
ionization edge included, holds several points), for: no UV background; no background with
Compton cooling and He excitation at z = 3; a power-law background at densities between the
table's nodes; and a TREECOOL-layout table written here (rates of J21 = 1, alpha = 1 scaled by
a reionization history, with He+ ionized late, so that the ratios of the rates change with z)
at redshifts between the table's slices. Checked: the relative error of Lambda, of Gamma and of
T, and of the net rate relative to Lambda + Gamma, below 1e-3 (the bound the table is built
for) wherever (Lambda + Gamma) / n_H^2 > 1e-60 erg cm^3 s^-1 (colder neutral gas has cooling
times above 1e25 Hubble times at any density; the error there is printed, not checked); and,
for the table background, that the photoionization rates onion interpolates at z agree with
log-log interpolation of the file here to 1e-9.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cooling_common as cc  # noqa: E402
from cooling_common import np, ov  # noqa: E402
from onion_validation import plt  # noqa: E402

args = ov.arguments(__doc__)
checks = ov.Checks("cooling table against the direct evaluation (bound 1e-3)")
KEYS = ["gamma_HI", "gamma_HeI", "gamma_HeII", "heat_HI", "heat_HeI", "heat_HeII"]


def errors(c):
    """Relative errors of the table: Lambda, Gamma, T and net / (Lambda + Gamma)."""
    scale = c["cooling"] + c["heating"]  # the CSV's rates are per n_H^2
    used = scale > 1e-60
    some = np.where(scale > 0, scale, 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = np.where(c["cooling"] > 0, np.abs(c["cooling_table"] / c["cooling"] - 1), 0.0)
        heat = np.where(c["heating"] > 0, np.abs(c["heating_table"] / c["heating"] - 1), 0.0)
    temp = np.abs(c["T_table"] / c["T"] - 1)
    net = np.abs(c["net_table"] - c["net"]) / some
    return used, {"Lambda": lam, "Gamma": heat, "T": temp, "net": net}


results = []


def check_case(name, c):
    used, e = errors(c)
    worst = {k: float(np.max(v[used])) for k, v in e.items()}
    cold = ~used & (c["cooling"] > 1e-200)
    tail = float(np.max(e["Lambda"][cold])) if np.any(cold) else 0.0
    at = c["T"][used][np.argmax(e["Lambda"][used])]
    print(f"  {name}: Lambda {worst['Lambda']:.3g} (at {at:.4g} K), Gamma {worst['Gamma']:.3g}, "
          f"T {worst['T']:.3g}, net {worst['net']:.3g}; cold tail (1e-200 < Lambda < 1e-60): {tail:.3g}")
    checks.less(f"{name}: max relative error of Lambda, Gamma, T, net", max(worst.values()), 1e-3)
    results.append((name, c, e, used))


dense = dict(t_min=10.0, t_max=1e9, per_dex=300)
check_case("no UVB, n_H = 1", cc.cooling_curve(args.onion, os.path.join(args.out, "none.csv"), nH=1.0, **dense))
check_case("no UVB, Compton + He excitation, z = 3, n_H = 0.37",
           cc.cooling_curve(args.onion, os.path.join(args.out, "none_extra.csv"), nH=0.37, z=3.0,
                            sets=["cooling.compton=true", "cooling.he_excitation=true"], **dense))
for nH in (3.3e-9, 2.1e-5, 0.37, 470.0):
    check_case(f"power law J21 = 1, n_H = {nH:g}",
               cc.cooling_curve(args.onion, os.path.join(args.out, f"powerlaw_{nH:g}.csv"), nH=nH,
                                sets=["cooling.uvb=powerlaw"], **dense))

# A TREECOOL-layout file: the J21 = 1 rates onion reports, times a reionization history.
ref = cc.cooling_curve(args.onion, os.path.join(args.out, "rates.csv"), t_min=1e4, t_max=1e5,
                       per_dex=1, sets=["cooling.uvb=powerlaw"]).photo
log1pz = np.arange(0.0, 1.0001, 0.02)
z = 10**log1pz - 1
amplitude = np.exp(-(((z - 2.5) / 2.0) ** 2))
he_late = 1.0 / (1.0 + np.exp((z - 3.0) / 0.3))  # He+ ionized at z ~ 3
rows = []
for l, a, h in zip(log1pz, amplitude, he_late):
    r = [ref[k] * a * (h if k.endswith("HeII") else 1.0) for k in KEYS]
    rows.append([l] + r)
treecool = os.path.join(args.out, "TREECOOL_synthetic")
with open(treecool, "w") as f:
    f.write("# log10(1+z) Gamma_HI Gamma_HeI Gamma_HeII heat_HI heat_HeI heat_HeII (synthetic)\n")
    for row in rows:
        f.write(" ".join(f"{v:.8e}" for v in row) + "\n")
rows = np.loadtxt(treecool)  # as onion reads them, rounded to 9 digits
for zz in (0.5, 2.345, 4.0):
    for nH in (1e-2, 10.0):
        c = cc.cooling_curve(args.onion, os.path.join(args.out, f"treecool_z{zz:g}_{nH:g}.csv"), nH=nH,
                             z=zz, uvb_file=treecool, **dense)
        check_case(f"TREECOOL-like, z = {zz:g}, n_H = {nH:g}", c)
    l = np.log10(1 + zz)
    i = np.searchsorted(log1pz, l) - 1
    w = (l - log1pz[i]) / (log1pz[i + 1] - log1pz[i])
    expect = rows[i, 1:] ** (1 - w) * rows[i + 1, 1:] ** w
    got = np.array([c.photo[k] for k in KEYS])
    checks.less(f"TREECOOL-like, z = {zz:g}: photo rates vs log-log interpolation of the file",
                np.max(np.abs(got / expect - 1)), 1e-9)

fig, axes = plt.subplots(2, 1, figsize=(9, 8), sharex=True)
for name, c, e, used in results:
    if "TREECOOL" in name and "n_H = 10" not in name:
        continue
    y = np.where(used, np.maximum(e["Lambda"], 1e-12), np.nan)
    axes[0].loglog(c["T"], y, lw=0.7, label=name)
    y = np.where(used, np.maximum(e["net"], 1e-12), np.nan)
    axes[1].loglog(c["T"], y, lw=0.7, label=name)
for ax, what in zip(axes, [r"$|\Lambda_{table} / \Lambda - 1|$", r"$|net_{table} - net| / (\Lambda + \Gamma)$"]):
    ax.axhline(1e-3, color="k", ls="--", lw=1)
    ax.set_ylabel(what)
    ax.set_ylim(1e-13, 1e-2)
axes[0].legend(fontsize=6, ncol=3, loc="lower left")
axes[1].set_xlabel("T [K]")
axes[0].set_title("cooling table vs direct evaluation (bound 1e-3, dashed)")
fig.tight_layout()
figure = os.path.join(args.out, "cooling_table_accuracy.png")
fig.savefig(figure, dpi=100)
ov.finish(checks, figure)
