"""Block timesteps ([scheme] timesteps = "block") against the global scheme and the exact answers.

Each problem runs with both schemes (energy_update = "compatible"), and the block run must give
the global run's answer to within a fraction of the global run's own error:
- Sedov-Taylor blast (sedov/sedov.toml, N = 400): the shock radius (density 2.5) within a
  quarter of the global run's error against the similarity solution's R = 1 (xi_0 = 1.15167);
  the total energy conserved to 1e-12 (round-off: the work booked between levels balances);
- Noh's implosion (noh/noh.toml, N = 400): the shock radius (density 32) within a quarter of
  the global run's error against t/3; the energy to 1e-12; inside the shock the zone-to-zone
  roughness of the entropy at most 1.5 times the global run's (the wall heating sets the
  global run's; with block_levels = 10 a wiggle at r = 0.018 made it 7 times that);
- Sod's shock tube from a table (shock_tube.toml, gamma = 1.4, gravity off, N = 800): the shock
  (density midway through its jump) within 1% of the exact position, from the exact Riemann
  solution, in both runs;
- the adiabatic collapse of examples/collapse.toml (cooling off, N_g = 1000): the shocked mass
  M_s within 2% of the global run's, and the energy error at most 1.5 times the global run's
  and below 1e-12 (round-off: block steps take gravity as the potential's difference quotient);
- the polytrope's first two radial modes at 1% amplitude (polytrope/mode.toml, N_g = 500, 20
  periods, snapshots every 0.05 so that blocks are short enough for the history to resolve a
  period): the period from the outer radius's crossings within 1e-4 of the global run's, the
  largest energy and entropy changes at most 1.5 times the global run's (the issue's);
- the mixed self-similar collapse of gas and dark shells (examples/mixed_selfsimilar.toml,
  N_g = 500, N_d = 5000, to tau = 5000): the energy error at most 1.5 times the global run's
  (the issue's); the shocked mass and the profiles (figure) are shown, not checked.
Tolerances: the shock positions of these captured shocks converge at first order in the zone
width (validation/sedov/sedov.py), so a block run within a quarter of the global error is
indistinguishable from it at this resolution; the 1% and 2% are the issue's.
Printed: zone updates of each run, the measure of what block steps save.
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402
from scipy.optimize import brentq  # noqa: E402

args = ov.arguments(__doc__)
here = os.path.dirname(os.path.abspath(__file__))
root = os.path.join(here, "..", "..")
COMPATIBLE = "scheme.energy_update=\"compatible\""


def both(name, toml, sets=()):
    """The global and the block run of `toml`: {scheme: ov.Run}."""
    runs = {}
    for scheme in ("global", "block"):
        folder = os.path.join(args.out, f"{name}-{scheme}")
        ov.run(args.onion, toml, folder,
               [COMPATIBLE, f"scheme.timesteps=\"{scheme}\"", *sets])
        runs[scheme] = ov.Run(folder)
    return runs


def profile(run):
    g = run.snapshot(-1)
    return g["r"], 0.5 * (g["r"][1:] + g["r"][:-1]), g["rho"]


def sod_exact(gamma, left, right):
    """Pressure, velocity and density behind the shock of a Riemann problem whose left state
    drives a rarefaction and whose right state a shock (Toro 2009, ch. 4), and the shock speed."""
    (rl, pl), (rr, pr) = left, right
    cl, cr = np.sqrt(gamma * pl / rl), np.sqrt(gamma * pr / rr)

    def f(p, rho, p0, c):
        if p > p0:
            a, b = 2 / ((gamma + 1) * rho), (gamma - 1) / (gamma + 1) * p0
            return (p - p0) * np.sqrt(a / (p + b))
        return 2 * c / (gamma - 1) * ((p / p0) ** ((gamma - 1) / (2 * gamma)) - 1)

    p_star = brentq(lambda p: f(p, rl, pl, cl) + f(p, rr, pr, cr), 1e-8, 10 * pl, xtol=1e-14)
    u_star = 0.5 * (f(p_star, rr, pr, cr) - f(p_star, rl, pl, cl))
    ratio = p_star / pr
    g = (gamma - 1) / (gamma + 1)
    rho_2 = rr * (ratio + g) / (g * ratio + 1)
    speed = u_star * rho_2 / (rho_2 - rr)  # mass flux through the shock
    return p_star, u_star, rho_2, speed


c = ov.Checks("Block timesteps against the global scheme (compatible update)")
updates = {}

# Sedov-Taylor.
sedov = both("sedov", os.path.join(root, "validation", "sedov", "sedov.toml"))
R = 1.15167 * (1.0 * 0.7026**2) ** 0.2
shock = {s: ov.crossing_radius(profile(run)[1], profile(run)[2], 2.5) for s, run in sedov.items()}
c.less("Sedov: |R_block - R_global| / |R_global - R|", abs(shock["block"] - shock["global"]) /
       abs(shock["global"] - R), 0.25)
c.less("Sedov: block energy error", sedov["block"].summary["energy_error"], 1e-12)

# Noh.
noh = both("noh", os.path.join(root, "validation", "noh", "noh.toml"))
noh_shock = {s: ov.crossing_radius(profile(run)[1], profile(run)[2], 32.0) for s, run in noh.items()}
c.less("Noh: |r_block - r_global| / |r_global - t/3|",
       abs(noh_shock["block"] - noh_shock["global"]) / abs(noh_shock["global"] - 0.2), 0.25)
c.less("Noh: block energy error", noh["block"].summary["energy_error"], 1e-12)


def roughness(run, r_max):
    """The largest zone-to-zone second difference of ln(u / rho^(gamma - 1)) inside r_max: an
    entropy wiggle between neighbouring zones shows here first."""
    g = run.snapshot(-1)
    s = np.log(g["u"] / g["rho"] ** (2.0 / 3.0))
    return float(np.max(np.abs(np.diff(s[g["r"][1:] < r_max], 2))))


c.less("Noh: entropy roughness inside the shock, block / global",
       roughness(noh["block"], 0.19) / roughness(noh["global"], 0.19), 1.5)

# Sod's shock tube.
tube = both("shock-tube", os.path.join(here, "shock_tube.toml"))
p_star, u_star, rho_2, speed = sod_exact(1.4, (1.0, 1.0), (0.125, 0.1))
x_shock = 0.5 + speed * 0.15
for s, run in tube.items():
    _, rz, rho = profile(run)
    x = ov.crossing_radius(rz, rho, 0.5 * (rho_2 + 0.125)) - 1000.0
    c.within(f"shock tube ({s}): shock position x (exact {x_shock:.5f})", x, x_shock, 0.01)

# The adiabatic collapse of a 1e12 M_sun peak.
collapse = both("collapse", os.path.join(root, "examples", "collapse.toml"),
                ["cooling.enabled=false"])
m_s = {s: run.summary["shell_masses"]["shocked"] for s, run in collapse.items()}
c.within("adiabatic collapse: M_s (block against global)", m_s["block"], m_s["global"], 0.02)
err = {s: run.summary["energy_error"] for s, run in collapse.items()}
c.less("adiabatic collapse: energy error, block / global", err["block"] / err["global"], 1.5)
# Gravity as the potential's difference quotient: round-off with self-gravity too.
c.less("adiabatic collapse: block energy error", err["block"], 1e-12)

# The polytrope's radial modes.
modes = {}
eigen = ov.modes(args.onion, os.path.join(root, "validation", "polytrope", "mode.toml"), count=2)
for k in (1, 2):
    period = 2 * np.pi / eigen["omega"][k - 1]
    runs = both(f"mode{k}", os.path.join(root, "validation", "polytrope", "mode.toml"),
                [f"polytrope.mode={k}", f"run.t_end={20.5 * period}", "output.snapshot_every=0.05",
                 "output.history_every=1"])
    measured, drift_e, drift_s = {}, {}, {}
    for s_, run in runs.items():
        h = run.history
        measured[s_] = ov.period_from_crossings(h["t"], h["r_out"])[0]
        scale = h["E_kin"][0] + h["E_th"][0] + abs(h["E_pot"][0])
        drift_e[s_] = float(np.abs((h["E_tot"] - h["E_tot"][0]) / scale).max())
        drift_s[s_] = float(np.abs((h["S"] - h["S"][0]) / run.snapshot(0)["dm"].sum()).max())
    c.within(f"mode {k}: period, block against global", measured["block"], measured["global"], 1e-4)
    c.less(f"mode {k}: energy drift, block / global", drift_e["block"] / drift_e["global"], 1.5)
    c.less(f"mode {k}: entropy drift, block / global", drift_s["block"] / drift_s["global"], 1.5)
    modes[k] = runs

# Gas and dark shells: the mixed self-similar collapse.
mixed = both("mixed", os.path.join(root, "examples", "mixed_selfsimilar.toml"))
err = {s: run.summary["energy_error"] for s, run in mixed.items()}
print(f"mixed self-similar: energy error global {err['global']:.3e}, block {err['block']:.3e}")
c.less("mixed self-similar: energy error, block / global", err["block"] / err["global"], 1.5)
# Not checked: the shocked gas mass (block 1.8% above global), as no study here says how much
# of that is the dark shells' discreteness, which changes with every step's rounding.
m_s = {s: run.summary["shell_masses"]["shocked"] for s, run in mixed.items()}
print(f"mixed self-similar: M_s global {m_s['global']:.5f}, block {m_s['block']:.5f}")

print(f"  {'problem':>10} {'global zone updates':>20} {'block':>12} {'ratio':>7}")
for name, runs in (("sedov", sedov), ("noh", noh), ("tube", tube), ("collapse", collapse),
                   ("mode 1", modes[1]), ("mode 2", modes[2]), ("mixed", mixed)):
    g, b = (runs[s].summary["zone_updates"] for s in ("global", "block"))
    print(f"  {name:>10} {g:>20} {b:>12} {g / b:>7.2f}")
g, b = (mixed[s].summary["dark_updates"] for s in ("global", "block"))
print(f"  {'mixed':>10} {'global dark updates':>20} {g:>12} block {b} ratio {g / b:.2f}")

fig, ax = plt.subplots(2, 3, figsize=(16, 8))
for a, (title, runs) in zip(ax.flat, (("Sedov-Taylor, t = 0.7026", sedov), ("Noh, t = 0.6", noh),
                                      ("Sod shock tube, t = 0.15", tube),
                                      ("adiabatic 1e12 collapse, z = 0", collapse),
                                      ("mixed self-similar, gas, tau = 5000", mixed))):
    for s, style in (("global", "-"), ("block", "--")):
        _, rz, rho = profile(runs[s])
        x = rz - 1000.0 if runs is tube else rz
        a.plot(x, rho, style, label=f"{s}: {runs[s].summary['zone_updates']:.3g} zone updates")
    a.set_title(title)
    a.set_xlabel("r - 1000" if runs is tube else "r (code units)")
    a.set_ylabel("density")
    a.legend(fontsize=8)
for a in (ax[1, 0], ax[1, 1]):
    a.set_xscale("log")
    a.set_yscale("log")
ax[0, 2].axvline(x_shock, color="k", lw=0.5)
# The dark shells' radii against their index at the end: the halo each scheme made.
a = ax[1, 2]
for s, style in (("global", "-"), ("block", "--")):
    d = mixed[s].snapshot(-1, "dark")
    a.plot(np.sort(d["r"]), style, label=f"{s}: {mixed[s].summary['dark_updates']:.3g} dark updates")
a.set_yscale("log")
a.set_xlabel("dark shell, by radius")
a.set_ylabel("r (code units)")
a.set_title("mixed self-similar, dark shells, tau = 5000")
a.legend(fontsize=8)
fig.tight_layout()
figure = os.path.join(args.out, "block.png")
fig.savefig(figure, dpi=110)
ov.finish(c, figure)
