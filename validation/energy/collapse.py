"""Issue 6, item 4: a cooling collapse with each energy integrator and freezing variant.

examples/collapse.toml (M_f = 1e12 solar masses, z_c = 2, pure fluid, N_g = 1000, no UV
background) to z = 0 with: explicit (eq 14 with the cooling timestep) and the two stiff
integrators (cvode, arkode-imex), each with freezing at c_f = 1e-2 and 1e-3; and the stiff
integrators without freezing for a budget of steps, to show how far they get (cooled gas
piles up on the wall; docs/physics.md, "Cooling collapses and the energy integrators"). Reported per run: steps, the share of
steps per timestep criterion, wall seconds, shocked and cooled mass at z = 0.

Checks (tolerances from the paper and from the integrators' own accuracy):
- the shocked mass M_s agrees between every run with freezing within 2% (cooling changes the
  shock's path only through the gas that has cooled and fallen away; 2% is about 10 shells);
- the cooled mass M_c of cvode and arkode-imex agrees within 1% (the same equation solved to
  rtol = 1e-6; what remains is which shell the freezing takes at which step);
- M_c of explicit and of the stiff integrators within 10%: the paper's own figure for how much
  the central boundary treatment moves M_c in this regime (§2.4, "can vary by ~10%");
- c_f = 1e-2 and 1e-3 give M_c within 10% for each integrator (§2.4: "virtually identical");
- the stiff integrators take no cooling-limited step and at least 2 times fewer hydro steps
  than explicit (the issue's aim).
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402

args = ov.arguments(__doc__)
toml = os.path.join(ov.ROOT, "examples", "collapse.toml")
BUDGET = 200000

runs = {}
for integrator in ("explicit", "cvode", "arkode-imex"):
    for c_f in (1e-2, 1e-3):
        name = f"{integrator}, c_f = {c_f:g}"
        folder = ov.run(args.onion, toml, os.path.join(args.out, f"{integrator}_{c_f:g}"),
                        [f"energy.integrator={integrator}", "energy.freezing=on", f"energy.c_f={c_f}"])
        runs[name] = ov.Run(folder)
for integrator in ("cvode", "arkode-imex"):
    name = f"{integrator}, no freezing"
    folder = ov.run(args.onion, toml, os.path.join(args.out, f"{integrator}_nofreeze"),
                    [f"energy.integrator={integrator}", "energy.freezing=off", f"run.max_steps={BUDGET}"])
    runs[name] = ov.Run(folder)

table = {}
for name, run in runs.items():
    s = run.summary
    m = s["shell_masses"]
    steps = s["steps"]
    table[name] = dict(M_s=m["shocked"], M_c=m["cooled"], M_c_dyn=m["cooled_within_dynamical_time"],
                       steps=steps, z=s["z"], wall=s["wall_seconds"],
                       shares={k: v / steps for k, v in s["limiter_steps"].items() if v})
    shares = ", ".join(f"{k} {100 * v:.0f}%" for k, v in table[name]["shares"].items())
    print(f"{name:28s}: z = {s['z']:.3f}, {steps:7d} steps ({shares}), {s['wall_seconds']:6.1f} s, "
          f"M_s = {m['shocked']:.3f}, M_c = {m['cooled']:.3f}, M_c(t_dyn) = {m['cooled_within_dynamical_time']:.3f} M_f")

c = ov.Checks("Cooling collapse, M_f = 1e12, z_c = 2: integrators and freezing")
frozen = [n for n in table if "no freezing" not in n]
m_s = np.array([table[n]["M_s"] for n in frozen])
c.less("spread of M_s over the runs with freezing (max/min - 1)", m_s.max() / m_s.min() - 1, 0.02)
for c_f in ("0.01", "0.001"):
    a, b, e = (table[f"{i}, c_f = {c_f}"]["M_c"] for i in ("cvode", "arkode-imex", "explicit"))
    c.within(f"M_c arkode-imex against cvode, c_f = {c_f}", b, a, 0.01)
    c.within(f"M_c explicit against cvode, c_f = {c_f}", e, a, 0.10)
for integrator in ("explicit", "cvode", "arkode-imex"):
    c.within(f"M_c at c_f = 1e-3 against 1e-2, {integrator}", table[f"{integrator}, c_f = 0.001"]["M_c"],
             table[f"{integrator}, c_f = 0.01"]["M_c"], 0.10)
for integrator in ("cvode", "arkode-imex"):
    t = table[f"{integrator}, c_f = 0.01"]
    c.true(f"{integrator}: no cooling-limited step", "cool" not in t["shares"])
    c.less(f"{integrator}: hydro steps over explicit's", t["steps"] / table["explicit, c_f = 0.01"]["steps"], 0.5)

fig, ax = plt.subplots(1, 2, figsize=(13, 4.8))
for k, (name, run) in enumerate(runs.items()):
    h = run.history
    style = "-" if "no freezing" not in name else ":"
    ax[0].plot(h["t"], h["M_c"], style, lw=1, color=f"C{k}", label=name)
    ax[0].plot(h["t"], h["M_s"], style, lw=0.6, color=f"C{k}", alpha=0.5)
    ax[1].semilogy(h["t"], h["dt"], style, lw=0.5, color=f"C{k}")
ax[0].set_xlabel("t / t0")
ax[0].set_ylabel(r"$M_c$ (thick), $M_s$ (thin) [$M_f$]")
ax[0].legend(fontsize=7)
ax[0].set_title("M_f = 1e12, z_c = 2: shocked and cooled mass")
ax[1].set_xlabel("t / t0")
ax[1].set_ylabel("dt / t0")
ax[1].set_title("timestep (dotted: no freezing, stopped at the step budget)")
fig.tight_layout()
path = os.path.join(args.out, "collapse.png")
fig.savefig(path, dpi=110)
ov.finish(c, path)
