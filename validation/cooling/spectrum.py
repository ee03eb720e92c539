"""A UV background given as a spectrum table J_nu(z) (`[cooling] uvb = "spectrum"`) against the
power law it was written from, through `onion cooling-curve`.

The table: J_21(z) (nu/nu_L)^-alpha(z) at 13 redshifts z = 0, 0.5, ..., 6, with a smooth
J_21(z) = exp(-((z - 2.5)/2)^2) and alpha(z) = 1 + 0.5 sin(z) (so that the shape changes with z),
at 40 frequencies per decade from nu/nu_L = 0.9 to 1e4, J written to 10 digits. onion
integrates it against the cross-sections into the six photo rates at each redshift when it
reads it. Checked:
- at the table's redshifts the six rates agree with those of the power law with the same J_21
  and alpha (`uvb = "powerlaw"`, integrated to infinity) to 1e-5: the quadrature is good to
  1e-10, and what the table leaves out above 1e4 nu_L is at most 4.9e-6 of a rate (He I
  heating at alpha = 0.5, whose integrand falls only as nu^-1.55 with Osterbrock's He I
  cross-section ~ nu^-2.05; measured in tests/test_cooling_uvb.cpp), for both cross-section sets;
- between them the rates are the log10(1 + z)-log(rate) interpolation of the rates at the
  table's redshifts (the TREECOOL path) to 1e-8 (the 10 printed digits);
- a J_21(z) history (`[cooling] j21_file`, alpha = 1) agrees with a spectrum table of the same
  J_21(z) (nu/nu_L)^-1 at and between the redshifts to 1e-5, and is zero above its last one.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cooling_common as cc  # noqa: E402
from cooling_common import np, ov  # noqa: E402
from onion_validation import plt  # noqa: E402

args = ov.arguments(__doc__)
checks = ov.Checks("UV background spectrum table against the power law (bounds 1e-5, 1e-8)")
KEYS = ["gamma_HI", "gamma_HeI", "gamma_HeII", "heat_HI", "heat_HeI", "heat_HeII"]
Z = np.arange(0.0, 6.0001, 0.5)
J21 = np.exp(-(((Z - 2.5) / 2.0) ** 2))
ALPHA = 1.0 + 0.5 * np.sin(Z)
NU = np.logspace(np.log10(0.9), 4.0, int(round(40 * (4.0 - np.log10(0.9)))) + 1)


def write_spectrum(path, j21, alpha):
    with open(path, "w") as f:
        f.write("# J_nu in 1e-21 erg s^-1 cm^-2 Hz^-1 sr^-1; rows nu/nu_L, columns z\n")
        f.write("z " + " ".join(f"{z:g}" for z in Z) + "\n")
        for x in NU:
            f.write(f"{x:.10e} " + " ".join(f"{j * x ** -a:.10e}" for j, a in zip(j21, alpha)) + "\n")
    return path


def rates(z, sets, name):
    c = cc.cooling_curve(args.onion, os.path.join(args.out, name + ".csv"), z=z, t_min=1e4,
                         t_max=1e5, per_dex=1, sets=["cooling.method=direct"] + sets)
    return np.array([c.photo[k] for k in KEYS])


def rel(a, b):
    return np.abs(a / b - 1.0)


spectrum = write_spectrum(os.path.join(args.out, "spectrum.txt"), J21, ALPHA)
flat = write_spectrum(os.path.join(args.out, "spectrum_alpha1.txt"), J21, np.ones_like(Z))
history = os.path.join(args.out, "j21.txt")
with open(history, "w") as f:
    f.write("# z J_21\n")
    for z, j in zip(Z, J21):
        f.write(f"{z:g} {j:.10e}\n")

node_errors = {}
at_nodes = {}
for cs in ("osterbrock", "verner"):
    spec = [f"cooling.uvb=spectrum", f"cooling.uvb_file={spectrum}", f"cooling.cross_sections={cs}"]
    got = np.array([rates(z, spec, f"spectrum_{cs}_{i}") for i, z in enumerate(Z)])
    ref = np.array([rates(0.0, ["cooling.uvb=powerlaw", f"cooling.j21={j!r}", f"cooling.alpha={a!r}",
                                f"cooling.cross_sections={cs}"], f"powerlaw_{cs}_{i}")
                    for i, (j, a) in enumerate(zip(J21, ALPHA))])
    err = rel(got, ref)
    node_errors[cs] = err
    at_nodes[cs] = got
    worst = np.unravel_index(np.argmax(err), err.shape)
    print(f"  {cs}: largest difference {err.max():.3g} ({KEYS[worst[1]]} at z = {Z[worst[0]]:g}, "
          f"alpha = {ALPHA[worst[0]]:.3f}); per rate: "
          + ", ".join(f"{k} {e:.2g}" for k, e in zip(KEYS, err.max(axis=0))))
    checks.less(f"{cs}: six rates at the table's redshifts vs the power law", err.max(), 1e-5)

# Between the table's redshifts: interpolation in log10(1 + z) of log(rate), as for TREECOOL.
spec = ["cooling.uvb=spectrum", f"cooling.uvb_file={spectrum}"]
between = np.array([0.25, 1.3, 2.345, 4.9])
worst = 0.0
for i, z in enumerate(between):
    l, ln = np.log10(1 + z), np.log10(1 + Z)
    k = np.searchsorted(ln, l) - 1
    w = (l - ln[k]) / (ln[k + 1] - ln[k])
    expect = at_nodes["osterbrock"][k] ** (1 - w) * at_nodes["osterbrock"][k + 1] ** w
    worst = max(worst, rel(rates(z, spec, f"between_{i}"), expect).max())
print(f"  between the redshifts: largest difference from log-log interpolation {worst:.3g}")
checks.less("rates between the table's redshifts vs log-log interpolation of its rows", worst, 1e-8)

# A J_21(z) history against the spectrum table of the same J_21(z) nu^-1.
worst = 0.0
for i, z in enumerate(np.concatenate([Z, between])):
    a = rates(z, ["cooling.uvb=powerlaw", "cooling.alpha=1", f"cooling.j21_file={history}"], f"hist_{i}")
    b = rates(z, ["cooling.uvb=spectrum", f"cooling.uvb_file={flat}"], f"flat_{i}")
    worst = max(worst, rel(a, b).max())
print(f"  J_21 history vs spectrum table (alpha = 1): largest difference {worst:.3g}")
checks.less("J_21(z) history vs spectrum table of the same J_21(z), alpha = 1", worst, 1e-5)
off = rates(6.5, ["cooling.uvb=powerlaw", f"cooling.j21_file={history}"], "hist_off")
checks.true("J_21(z) history: zero above its last redshift", np.all(off == 0.0), f"{off.max():g}")

# Figure: the rates against z, sampled densely, and the differences at the nodes.
zs = np.linspace(0.0, 6.0, 49)
dense = np.array([rates(z, spec, f"dense_{i}") for i, z in enumerate(zs)])
fig, axes = plt.subplots(2, 1, figsize=(8, 8))
for j, k in enumerate(KEYS):
    scale = 1.0 if j < 3 else 1e11  # heating in 1e-11 erg s^-1 to share the axis
    line, = axes[0].semilogy(zs, dense[:, j] * scale, lw=1, label=k + ("" if j < 3 else r" $\times 10^{11}$"))
    axes[0].semilogy(Z, at_nodes["osterbrock"][:, j] * scale, "o", ms=3, color=line.get_color())
axes[0].set_xlabel("z")
axes[0].set_ylabel(r"$\Gamma$ [s$^{-1}$], heat $\times 10^{11}$ [erg s$^{-1}$]")
axes[0].set_title(r"spectrum table $J_{21}(z)(\nu/\nu_L)^{-\alpha(z)}$: lines onion between rows, dots at rows")
axes[0].legend(fontsize=7, ncol=2)
for cs, marker in (("osterbrock", "o"), ("verner", "s")):
    for j, k in enumerate(KEYS):
        axes[1].semilogy(Z, np.maximum(node_errors[cs][:, j], 1e-14), marker, ms=3,
                         label=k if cs == "osterbrock" else ("Verner et al. (squares)" if j == 0 else None))
axes[1].axhline(1e-5, color="k", ls="--", lw=1)
axes[1].set_xlabel("z  (alpha = 1 + 0.5 sin z)")
axes[1].set_ylabel("|spectrum / power law - 1|  (1e-14: all 10 digits equal)")
axes[1].legend(fontsize=6, ncol=3)
fig.tight_layout()
figure = os.path.join(args.out, "cooling_spectrum.png")
fig.savefig(figure, dpi=100)
ov.finish(checks, figure)
