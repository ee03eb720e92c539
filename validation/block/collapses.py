"""Cooling collapses on block timesteps against the global scheme (issue 20), label long.

The 2-sigma peak of examples/collapse.toml (pure fluid, z_c = 2, N_g = 1000, to z = 0) at
M_f = 1e9, 1e12, 1e14 and 1e16 M_sun, with the compatible update, each run with global and
with block timesteps: explicit with freezing (the paper's scheme), arkode-imex and cvode
without freezing (the wall accreting cold gas), and explicit with freezing for the mixed peak
of Figs 11-12 (Omega_b = 0.1, N_g = 500 and N_d = 10^4 dark shells, which cross as the halo
virialises: the dark shells' steps and bookings of block timesteps). Checks, per run: the shocked and cooled masses
M_s and M_c of the block run within 2% of the global run's, and its energy error no worse
than 1.5 times the global run's (the issue's tolerances). Printed: zone updates and wall
seconds of both, and their ratios. Figure: M_s and M_c against M_f, both schemes.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402

def options(p):
    p.add_argument("--masses", default="1e9,1e12,1e14,1e16",
                   help="filter masses in M_sun, comma-separated")
    p.add_argument("--integrators", default="explicit,arkode-imex,cvode,mixed",
                   help="which series, comma-separated")


args = ov.arguments(__doc__, options)
here = os.path.dirname(os.path.abspath(__file__))
toml = os.path.join(here, "..", "..", "examples", "collapse.toml")
masses = [float(m) for m in args.masses.split(",")]
integrators = {"explicit": ["energy.integrator=\"explicit\"", "energy.freezing=\"on\""],
               "arkode-imex": ["energy.integrator=\"arkode-imex\"", "energy.freezing=\"off\"",
                               "boundary.accrete=true"],
               "cvode": ["energy.integrator=\"cvode\"", "energy.freezing=\"off\"",
                         "boundary.accrete=true"],
               "mixed": ["energy.integrator=\"explicit\"", "energy.freezing=\"on\"",
                         "cosmology.omega_b=0.1", "initial.n_shells=500", "dark.n_shells=10000"]}
integrators = {k: v for k, v in integrators.items() if k in args.integrators.split(",")}

c = ov.Checks("Cooling collapses on block timesteps against global (compatible update)")
table = []
for mass in masses:
    for name, sets in integrators.items():
        summary = {}
        for scheme in ("global", "block"):
            folder = os.path.join(args.out, f"M{mass:.0e}-{name}-{scheme}")
            ov.run(args.onion, toml, folder,
                   [f"peak.filter_mass={mass!r}", "scheme.energy_update=\"compatible\"",
                    f"scheme.timesteps=\"{scheme}\"", "output.snapshot_every=0.05", *sets])
            summary[scheme] = ov.Run(folder).summary
        g, b = summary["global"], summary["block"]
        label = f"M_f = {mass:.0e}, {name}"
        for key in ("shocked", "cooled"):
            mg, mb = g["shell_masses"][key], b["shell_masses"][key]
            if mg > 0.0:
                c.within(f"{label}: M_{key[0]} block against global", mb, mg, 0.02)
            else:
                c.less(f"{label}: M_{key[0]} block (global: 0), in M_f", mb, 0.02)
        c.less(f"{label}: energy error, block / global", b["energy_error"] / g["energy_error"], 1.5)
        table.append((mass, name, g, b))

print(f"  {'M_f':>7} {'integrator':>12} {'updates g/b':>12} {'wall g':>7} {'wall b':>7} "
      f"{'M_s g':>7} {'M_s b':>7} {'M_c g':>7} {'M_c b':>7}")
for mass, name, g, b in table:
    print(f"  {mass:>7.0e} {name:>12} {g['zone_updates'] / b['zone_updates']:>12.1f} "
          f"{g['wall_seconds']:>7.1f} {b['wall_seconds']:>7.1f} "
          f"{g['shell_masses']['shocked']:>7.3f} {b['shell_masses']['shocked']:>7.3f} "
          f"{g['shell_masses']['cooled']:>7.3f} {b['shell_masses']['cooled']:>7.3f}")

fig, ax = plt.subplots(1, len(integrators), figsize=(4.7 * len(integrators), 4.2), sharey=True,
                       squeeze=False)
for a, name in zip(ax[0], integrators):
    rows = [(m, g, b) for m, n, g, b in table if n == name]
    x = [m for m, _, _ in rows]
    for key, colour in (("shocked", "C0"), ("cooled", "C1")):
        a.semilogx(x, [g["shell_masses"][key] for _, g, _ in rows], "o-", color=colour,
                   label=f"M_{key[0]} global")
        a.semilogx(x, [b["shell_masses"][key] for _, _, b in rows], "x--", color=colour,
                   label=f"M_{key[0]} block")
    a.set_title(name)
    a.set_xlabel("M_f (M_sun)")
    a.legend(fontsize=8)
ax[0, 0].set_ylabel("mass / M_f at z = 0")
fig.tight_layout()
figure = os.path.join(args.out, "collapses.png")
fig.savefig(figure, dpi=110)
ov.finish(c, figure)
