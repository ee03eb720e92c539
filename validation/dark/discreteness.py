"""§3.4: discreteness of dark shells crossing gas shells, against their mass ratio.

A mixed top hat (discreteness.toml: delta_i = 0.3, R_i = 1, r_outer = 2, Hubble flow,
omega_b = 0.5, N_g = 200 nearly cold gas zones) collapses at t = 37; the gas shocks on the wall
and the dark shells, crossing each other and the gas, oscillate through it. Each dark shell
crossing a gas zone changes the mass inside it by a step; the paper: "this spurious agitation
leads to low-level shocks and associated entropy production. [...] this effect becomes
negligible when the mass ratio is unity or smaller".

The runs differ only in N_d = 20 ... 6,000, i.e. the ratio of dark-shell to gas-shell mass
m_d / m_g = N_g / N_d (equal shares) from 10 to 1/30. Measured at t = 80 (3.5 top-hat
dynamical times after the collapse): the specific entropy produced in every gas zone,
ds = s(80) - s(0), s = ln(p / rho^gamma) / (gamma - 1). The spurious part is the departure
from the run with the smallest ratio (1/30, converged: the run at 1/10 agrees with it to
1e-4): the mass-weighted rms of ds - ds_ref over the zones that every run has shocked (ds > 1
in all: the inner 38% of the gas), relative to the mean ds_ref of those zones (12.8). Measured,
the effect of coarse dark shells is not a uniform excess but a scrambling of the shocked gas's
entropy, zone by zone, by up to +-12 (the lumpy gravity of a few heavy shells sends a sequence
of weak shocks through the gas instead of one accretion shock); its mean is printed too.

Checks: the rms departure falls monotonically with the ratio; it is below 5% of the entropy
the shock produces for ratios <= 1 ("negligible"), and above 10% for ratios >= 3 (it grows
above unity); the run at ratio 1/10 agrees with the reference to 1%.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402

args = ov.arguments(__doc__)
here = os.path.dirname(os.path.abspath(__file__))
toml = os.path.join(here, "discreteness.toml")
N_GAS, GAMMA = 200, 5.0 / 3.0
n_dark = [20, 60, 200, 600, 2000, 6000]
ratio = {n: N_GAS / n for n in n_dark}  # equal mass shares: m_d / m_g = N_g / N_d


def entropy_produced(run):
    a, b = run.snapshot(0), run.snapshot(-1)
    s = [np.log(x["p"] / x["rho"] ** GAMMA) / (GAMMA - 1) for x in (a, b)]
    return s[1] - s[0], a["dm"]


runs = {n: ov.Run(ov.run(args.onion, toml, os.path.join(args.out, f"nd{n}"), [f"dark.n_shells={n}"]))
        for n in n_dark}
ds = {n: entropy_produced(runs[n])[0] for n in n_dark}
dm = entropy_produced(runs[n_dark[0]])[1]
ref = n_dark[-1]
shocked = np.all([ds[n] > 1.0 for n in n_dark], axis=0)
mass_frac = np.cumsum(dm) / dm.sum()
s_ref = float(np.sum((dm * ds[ref])[shocked]) / np.sum(dm[shocked]))
w = dm[shocked] / np.sum(dm[shocked])
excess = {n: float(np.sum(w * (ds[n] - ds[ref])[shocked])) / s_ref for n in n_dark[:-1]}
rms = {n: float(np.sqrt(np.sum(w * (ds[n] - ds[ref])[shocked] ** 2))) / s_ref for n in n_dark[:-1]}

c = ov.Checks("mixed collapse: spurious entropy against the dark/gas shell mass ratio (§3.4)")
c.true("shocked in every run: at least 25% of the gas mass",
       shocked.sum() >= 0.25 * N_GAS, f"{shocked.sum()} zones, up to mass fraction "
       f"{mass_frac[shocked].max():.2f}")
vals = [rms[n] for n in n_dark[:-1]]
c.true("rms departure falls monotonically as the ratio falls (10, 3.3, 1, 0.33, 0.1)",
       all(a > b for a, b in zip(vals, vals[1:])), ", ".join(f"{v:.3g}" for v in vals))
for n in n_dark[:-1]:
    q = ratio[n]
    if q <= 1.0:
        c.less(f"ratio {q:.3g}: rms departure / shock entropy (negligible)", rms[n], 0.05)
    else:
        c.less(f"ratio {q:.3g}: 0.1 / (rms departure / shock entropy) (grows above 1)", 0.1 / rms[n], 1.0)
c.less("ratio 0.1 against the reference 1/30 (converged)", rms[2000], 0.01)
print(f"  mean entropy produced in the shocked zones (reference, ratio 1/30): {s_ref:.3f}")
for n in n_dark:
    s = runs[n].summary
    print(f"  N_d = {n:5d}, m_d/m_g = {ratio[n]:6.3g}: rms {rms.get(n, 0.0):.4f}, mean {excess.get(n, 0.0):+.4f}, "
          f"total entropy change per mass {s['entropy_change_per_mass']:.3f}, energy error "
          f"{s['energy_error']:.2e}, {s['steps']} steps, {s['wall_seconds']:.2f} s")

fig, ax = plt.subplots(1, 2, figsize=(12, 4.8))
for n in n_dark:
    ax[0].plot(mass_frac, ds[n], lw=0.9, label=f"m_d/m_g = {ratio[n]:.3g}")
ax[0].axvspan(0, mass_frac[shocked].max(), color="gray", alpha=0.12, label="zones compared")
ax[0].set_xlabel("gas mass fraction inside the zone")
ax[0].set_ylabel("entropy produced, ds = s(t=80) - s(0)")
ax[0].legend(fontsize=8)
q = [ratio[n] for n in n_dark[:-1]]
ax[1].loglog(q, [max(abs(v), 1e-5) for v in vals], "o-")
ax[1].axvline(1.0, color="gray", lw=0.6)
ax[1].axhline(0.05, color="r", lw=0.6, label="5%")
ax[1].set_xlabel("dark-shell mass / gas-shell mass")
ax[1].set_ylabel("rms departure of ds in the shocked gas / shock entropy")
ax[1].legend()
fig.suptitle("Mixed top hat, N_g = 200, omega_b = 0.5: discreteness of crossing dark shells "
             "(Thoul & Weinberg §3.4)")
fig.tight_layout()
figure = os.path.join(args.out, "dark_discreteness.png")
fig.savefig(figure, dpi=100)
ov.finish(c, figure)
