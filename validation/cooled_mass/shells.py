"""§4.2, Figs 8-10: the histories of the four fluid shells A-D of pure-fluid cooling collapses.

examples/collapse.toml (peak profile, z_c = 2, N_g = 1000, pure fluid, no UV background) with
the paper's scheme (explicit energy update with the cooling timestep, freezing c_f = 1e-2) for
the four filter masses of Fig 8, each followed through the shell of the paper's interior mass:
A: M_f = 2.17e7 M_sun (6.3e7 / 2.9), 2.9 M_f; B: 1e8, 3.2 M_f; C: 1e14, 3.2 M_f; D: 1e16,
3.2 M_f; and the 3.2 M_f shell of a run without cooling (the dot-dashed line of Fig 8: without
cooling r/R_f against t/t0 is the same for every M_f, Fig 7).

Fig 8: r/R_f against t/t0. Fig 9: the post-shock tracks in the log T - log nbar_H plane with
points at the paper's intervals (0.1, 0.0012, 0.025, 0.1 t0 for A-D), contours of
t_cool/t_dyn (dotted; t_cool at n_H = 4 nbar_H as the paper assumes), t_cool = t0 and
t_dyn = t0 (dashed) and constant Jeans mass (solid). Fig 10: T and t_cool/t_dyn (at the
shell's own density) against t/t0. t_dyn = (3 pi / (16 G rhobar))^(1/2), shell_history.py.

The behaviour the paper describes for each shell, checked:
A  "post-shock temperature smaller than 1e4 K ... remains nearly pressure supported ...
   compresses the shell, increasing its density and temperature adiabatically. The ratio of
   cooling time to dynamical time is large": T < 1e4 K for 0.05 t0 after the shock,
   t_cool/t_dyn > 10 there, and T/rho^(2/3) (adiabatic) constant within 10% from 0.05 t0
   after the shock to t0 while T rises by more than 1.5x.
   Not reproduced, and not checked: "Eventually, compression pushes the shell temperature
   above 1e4 K; the cooling time drops rapidly, and the shell collapses". In onion shell A
   reaches only about 6,800 K by z = 0 (the same at N_g = 5000): see docs/cooled-mass.md (Figs 11-12,
   the transition mass).
B  "collapses to r = 0 isothermally, at the free-fall rate, with no phase of pressure
   support. The post-shock evolution is extremely rapid": frozen within 2 dynamical times
   (at the shock) of its shock, r falling throughout, and its peak temperature between 1e4
   and 2e4 K (isothermal at the edge of the cooling curve). onion's shock heats B to ~6,000 K
   only, where the paper has "just slightly higher than 1e4 K" (the same disagreement as A).
C  "Immediately after the shock, the cooling time exceeds the dynamical time by more than a
   factor of 10 ... nearly adiabatic compression ... close to the border of Jeans stability,
   so it follows a track of constant Jeans mass ... the ratio of cooling time to dynamical
   time decreases steadily. Once t_cool < t_dyn, the shell cools rapidly to 1e4 K and
   collapses": t_cool/t_dyn > 10 just after the shock; M_J (at nbar_H) within a factor 2 of
   its median while t_cool > 3 t_dyn; t_cool/t_dyn falling over 80% of the 0.05 t0 intervals
   after the shock and by more than 20% in all (onion: 33 -> 26 before the plunge; the
   paper's Fig 10 is not quantified); cooled (below 1.2e4 K) and frozen before t0, within
   0.05 t0 of the last snapshot with t_cool >= t_dyn.
D  "The post-shock cooling time is again much longer than a dynamical time ... comparable to
   the age of the universe, so shell D evolves quasi-statically and never enters a rapid
   cooling phase": t_cool > 10 t_dyn at every snapshot to t0, never cooled or frozen, and
   t_cool (at 4 nbar_H, as the paper's Fig 9) after the shock within a factor 10 of t0.
Label `long`: five collapses, about 3 minutes on one core (D alone takes 2.3 million steps).
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402
import shell_history as sh  # noqa: E402

args = ov.arguments(__doc__)
collapse = os.path.join(ov.ROOT, "examples", "collapse.toml")
paper = ["energy.integrator=explicit", "energy.freezing=auto", "output.history_every=1000"]
# name: filter mass (M_sun), interior mass (M_f), snapshot interval and end (t0), Fig 9 spacing
SHELLS = {"A": (2.17e7, 2.9, 0.01, 1.0, 0.1), "B": (1e8, 3.2, 0.0005, 0.42, 0.0012),
          "C": (1e14, 3.2, 0.005, 1.0, 0.025), "D": (1e16, 3.2, 0.01, 1.0, 0.1)}
curve = sh.CoolingCurve(args.onion)
hist = {}
for name, (m_f, mass, every, t_end, _) in SHELLS.items():
    folder = ov.run(args.onion, collapse, os.path.join(args.out, name),
                    paper + [f"peak.filter_mass={m_f}", f"output.snapshot_every={every}", f"run.t_end={t_end}"])
    hist[name] = sh.ShellHistory(folder, mass, curve)
adiabatic = sh.ShellHistory(ov.run(args.onion, collapse, os.path.join(args.out, "no_cooling"),
                                   paper + ["cooling.enabled=false", "output.snapshot_every=0.01"]), 3.2, curve)
t0 = hist["A"].t0_s
for name, h in hist.items():
    print(f"shell {name}: zone {h.zone}, interior mass {h.mass_msun:.3g} M_sun; t_shock {h.t_shock:.4f}, "
          f"cooled {h.t_cooled:.4f}, frozen {h.t_frozen:.4f} t0; max T {h.T.max():.4g} K")


def after(h, dt):
    """Snapshots from `dt` (t0) after the shock on."""
    return h.t >= h.t_shock + dt


c = ov.Checks("Figs 8-10: shells A-D of pure-fluid cooling collapses, z_c = 2")
# A
a = hist["A"]
early = after(a, 0.0) & ~after(a, 0.05)
c.less("A: max T within 0.05 t0 of the shock, K (paper: below 1e4 K)", a.T[early].max(), 1e4)
c.true("A: t_cool/t_dyn > 10 within 0.05 t0 of the shock (paper: large)",
       (a.t_cool[early] / a.t_dyn[early]).min() > 10, f"min {(a.t_cool[early] / a.t_dyn[early]).min():.3g}")
late = after(a, 0.05)
entropy = a.T[late] / a.rho[late] ** (2 / 3)
c.less("A: spread of T/rho^(2/3) from 0.05 t0 after the shock to t0 (adiabatic)",
       entropy.max() / entropy.min() - 1, 0.10)
c.true("A: T rises by more than 1.5x over that time (compression)", a.T[late][-1] > 1.5 * a.T[late][0],
       f"{a.T[late][0]:.0f} K -> {a.T[late][-1]:.0f} K")
print(f"  (disagreement, not checked) A: paper 'compression pushes the shell temperature above 1e4 K'; "
      f"onion: {a.T[-1]:.0f} K at t = {a.t[-1]:.3f} t0")
# B
b = hist["B"]
at_shock = np.searchsorted(b.t, b.t_shock)
tdyn_shock = b.t_dyn[at_shock] / t0
c.less("B: (t_frozen - t_shock) / t_dyn at the shock (paper: free fall, no pressure support)",
       (b.t_frozen - b.t_shock) / tdyn_shock, 2.0)
post = after(b, 0.0)
c.true("B: r falls at every snapshot after the shock", np.all(np.diff(b.r[post]) < 0))
c.true("B: peak T in [1e4, 2e4] K (isothermal at the edge of the cooling curve)",
       1e4 <= b.T.max() <= 2e4, f"{b.T.max():.4g} K")
print(f"  (disagreement, not checked) B: paper 'post-shock temperature just slightly higher than 1e4 K'; "
      f"onion: {b.T[after(b, 0.0) & ~after(b, 0.005)].max():.0f} K within 0.005 t0 of the shock")
# C
h = hist["C"]
ratio = h.t_cool / h.t_dyn
first = np.argmax(after(h, 0.0) & (h.T > 0))
c.less("C: 10 / (t_cool/t_dyn) just after the shock (paper: > 10)", 10.0 / ratio[first], 1.0)
slow = after(h, 0.0) & (ratio > 3)
mu = np.interp(np.log10(h.T[slow]), curve.log_t, curve.mu)
m_jeans = (np.pi * sh.K_B / (sh.G_CGS * sh.M_P * mu)) ** 1.5 * h.T[slow] ** 1.5 * h.rho_mean[slow] ** -0.5
c.less("C: max |log10 M_J / median| while t_cool > 3 t_dyn (paper: constant Jeans mass)",
       np.abs(np.log10(m_jeans / np.median(m_jeans))).max(), np.log10(2.0))
grid = np.arange(h.t_shock + 0.05, h.t[-1], 0.05)
sampled = np.interp(grid, h.t, ratio)
falls = np.diff(sampled) < 0
c.true("C: t_cool/t_dyn falls over at least 80% of the 0.05 t0 intervals after the shock, and by > 20% "
       "(paper: decreases steadily)", falls.mean() >= 0.8 and sampled[-1] < 0.8 * sampled[0],
       " ".join(f"{x:.3g}" for x in sampled))
c.true("C: cooled and frozen before t0", h.t_frozen < 1.0 and h.t_cooled < 1.0,
       f"cooled {h.t_cooled:.4f}, frozen {h.t_frozen:.4f} t0")
t_slow = h.t[after(h, 0.0) & (ratio >= 1)][-1]  # the last snapshot before rapid cooling
c.less("C: t_frozen - (last t with t_cool >= t_dyn), t0 (paper: cools rapidly once t_cool < t_dyn)",
       h.t_frozen - t_slow, 0.05)
# D
d = hist["D"]
dpost = after(d, 0.0) & (d.T > 0)
c.true("D: t_cool > 10 t_dyn at every snapshot after the shock to t0 (paper: never rapid cooling)",
       np.all(d.t_cool[dpost] > 10 * d.t_dyn[dpost]), f"min {(d.t_cool[dpost] / d.t_dyn[dpost]).min():.3g}")
c.true("D: never cooled or frozen", np.isnan(d.t_cooled) and np.isnan(d.t_frozen))
k = np.argmax(dpost)
tc4 = curve.t_cool(4 * d.rho_mean[k], d.u[k], d.T[k]) / t0
c.true("D: post-shock t_cool at 4 nbar_H within 10x of t0 (paper: comparable to the age)",
       0.1 < tc4 < 10, f"{tc4:.3g} t0")

# Figures
colours = {"A": "C0", "B": "C1", "C": "C2", "D": "C3"}
fig, ax = plt.subplots(figsize=(6.5, 5))
for name, h in hist.items():
    ax.plot(h.t, h.r / h.r_f, color=colours[name], label=f"{name}: {h.mass_msun:.2g} M$_\\odot$")
ax.plot(adiabatic.t, adiabatic.r / adiabatic.r_f, "k-.", lw=1, label="no cooling")
ax.set(xlabel="t / t$_0$", ylabel="r / R$_f$", title="Fig 8: shell trajectories, z$_c$ = 2", xlim=(0, 1), ylim=(0, None))
ax.legend()
fig.savefig(os.path.join(args.out, "fig8.png"), dpi=120, bbox_inches="tight")

fig, ax = plt.subplots(figsize=(6.5, 6))
log_n = np.linspace(-6, 2, 161)
log_t = np.linspace(3.3, 9.5, 249)
nn, tt = np.meshgrid(10**log_n, 10**log_t)
rho_bar = nn * sh.M_P / curve.hydrogen_fraction
mu_grid = np.interp(np.log10(tt), curve.log_t, curve.mu)
u_grid = 1.5 * sh.K_B * tt / (mu_grid * sh.M_P)
tcool = curve.t_cool(4 * rho_bar, u_grid, tt)
tdyn = sh.t_dyn(rho_bar)
with np.errstate(divide="ignore"):
    ax.contour(log_n, log_t, np.log10(tcool / tdyn), levels=[-2, -1, 0, 1, 2], colors="grey", linestyles=":")
    ax.contour(log_n, log_t, np.log10(tcool / t0), levels=[0], colors="k", linestyles="--")
ax.contour(log_n, log_t, np.log10(tdyn / t0), levels=[0], colors="k", linestyles="--")
mj = (np.pi * sh.K_B / (sh.G_CGS * sh.M_P * mu_grid)) ** 1.5 * tt**1.5 * rho_bar**-0.5 / 1.989e33
ax.contour(log_n, log_t, np.log10(mj), levels=range(6, 18, 2), colors="k", linewidths=0.6)
for name, h in hist.items():
    post = after(h, 0.0) & (h.T > 0)
    ax.plot(np.log10(h.n_h_mean[post]), np.log10(h.T[post]), "--" if name == "A" else "-", color=colours[name],
            label=name)
    step = SHELLS[name][4]
    marks = np.arange(h.t_shock, h.t[post][-1], step)
    ax.plot(np.interp(marks, h.t[post], np.log10(h.n_h_mean[post])),
            np.interp(marks, h.t[post], np.log10(h.T[post])), "o", ms=3, color=colours[name])
ax.set(xlabel="log $\\bar n_H$ (cm$^{-3}$)", ylabel="log T (K)", xlim=(-5, 1), ylim=(3.3, 9.5),
       title="Fig 9: post-shock tracks; dotted t$_{cool}$/t$_{dyn}$ = 0.01-100, dashed = t$_0$, solid M$_J$")
ax.legend(loc="upper left")
fig.savefig(os.path.join(args.out, "fig9.png"), dpi=120, bbox_inches="tight")

fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.5, 7), sharex=True)
for name, h in hist.items():
    post = h.T > 0
    top.semilogy(h.t[post], h.T[post], color=colours[name], label=name)
    bottom.semilogy(h.t[post], (h.t_cool / h.t_dyn)[post], color=colours[name])
top.axhline(1e4, color="grey", lw=0.5)
bottom.axhline(1.0, color="grey", lw=0.5)
top.set(ylabel="T (K)", title="Fig 10: temperature and t$_{cool}$/t$_{dyn}$ of shells A-D")
bottom.set(xlabel="t / t$_0$", ylabel="t$_{cool}$ / t$_{dyn}$", xlim=(0.15, 1), ylim=(1e-3, 1e4))
top.legend()
fig.savefig(os.path.join(args.out, "fig10.png"), dpi=120, bbox_inches="tight")
ov.finish(c, os.path.join(args.out, "fig8.png, fig9.png, fig10.png"))
