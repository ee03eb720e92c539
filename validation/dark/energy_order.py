"""Energy conservation of mixed and pure dark runs against the step size, with both updates.

The mixed top hat of tests/regression/mixed_tophat.toml (§3.4: N_g = 50, N_d = 500, Omega_b =
0.5, r_c = 0.05) and the same top hat of dark shells alone (N_g = 0, Omega_b = 0), each to
t = 45: through the collapse at t = 37, the shock of the gas and the dark shells' crossings
and bounces off r_c. Three step sizes, c_C and c_d halved together: (0.2, 0.04), (0.1, 0.02),
(0.05, 0.01). Energy error: max over every step's history row of |E_tot - E_tot(0)| /
(K + U + |W|)(0).

With [scheme] energy_update = "compatible" every shell's kick integrates the force piecewise
over the crossings and bounces inside its step (gravity/crossings.hpp), so the error falls at
second order in dt: the check is an order of at least 1.8 per halving in both runs (measured
1.93-1.99; the midpoint step's order is 2, and the coarsest step is not yet asymptotic in the
pure dark run). Before the crossings were integrated the mixed run converged at first order
(orders 1.3 and 1.5 here), as eq (14) still does (reported, not checked: the paper's update is
kept as printed). At the finest step the compatible error must also be below eq (14)'s.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402

args = ov.arguments(__doc__)
toml = os.path.join(ov.ROOT, "tests", "regression", "mixed_tophat.toml")
STEPS = [(0.2, 0.04), (0.1, 0.02), (0.05, 0.01)]
CASES = {"mixed": [], "pure dark": ["initial.n_shells=0", "cosmology.omega_b=0"]}
UPDATES = ("compatible", "paper")
MIN_ORDER = 1.8


def error_curve(run):
    h = run.history
    scale = h["E_kin"][0] + h["E_th"][0] + abs(h["E_pot"][0])
    return h["t"], np.abs(h["E_tot"] - h["E_tot"][0]) / scale


runs = {}
for case, sets in CASES.items():
    for update in UPDATES:
        for c_courant, c_dyn in STEPS:
            folder = os.path.join(args.out, f"{case.replace(' ', '_')}-{update}-{c_dyn:g}")
            runs[case, update, c_dyn] = ov.Run(ov.run(args.onion, toml, folder, [
                "run.t_end=45", "output.history_every=1", "output.snapshot_every=0",
                f"scheme.c_courant={c_courant}", f"scheme.c_dyn={c_dyn}",
                f"scheme.energy_update={update}", *sets]))
errors = {key: float(np.max(error_curve(run)[1])) for key, run in runs.items()}

c = ov.Checks("mixed and pure dark top hat to t = 45: energy error against dt, both updates")
for case in CASES:
    for update in UPDATES:
        e = [errors[case, update, c_dyn] for _, c_dyn in STEPS]
        orders = [np.log2(a / b) for a, b in zip(e, e[1:])]
        detail = ", ".join(f"{x:.3e}" for x in e) + "; orders " + ", ".join(f"{o:.2f}" for o in orders)
        if update == "compatible":
            c.true(f"{case}, compatible: second order (each order >= {MIN_ORDER})",
                   min(orders) >= MIN_ORDER, detail)
        else:
            print(f"  {case}, paper: {detail}")
    fine = STEPS[-1][1]
    c.less(f"{case}, finest step: compatible error / paper error",
           errors[case, "compatible", fine] / errors[case, "paper", fine], 1.0)
for key, run in runs.items():
    s = run.summary
    print(f"  {key[0]:9s} {key[1]:10s} c_d = {key[2]:<5g}: {s['steps']:6d} steps, "
          f"{s['wall_seconds']:.2f} s, energy error {errors[key]:.3e}")

fig, ax = plt.subplots(1, 2, figsize=(12, 4.8))
dts = np.array([c_dyn for _, c_dyn in STEPS])
for case, marker in zip(CASES, ("o", "s")):
    for update, style in zip(UPDATES, ("-", "--")):
        ax[0].loglog(dts, [errors[case, update, d] for d in dts], marker + style,
                     label=f"{case}, {update}")
for slope, anchor in ((1, errors["mixed", "paper", dts[0]]), (2, errors["mixed", "compatible", dts[0]])):
    ax[0].loglog(dts, anchor * (dts / dts[0]) ** slope, ":", color="gray", lw=0.8)
    ax[0].text(dts[-1], anchor * (dts[-1] / dts[0]) ** slope, f" dt^{slope}", fontsize=8,
               color="gray")
ax[0].set_xlabel("c_d (c_C = 5 c_d)")
ax[0].set_ylabel("max |E - E(0)| / (K + U + |W|)(0), to t = 45")
ax[0].legend(fontsize=8)
for update, style in zip(UPDATES, ("-", "--")):
    t, e = error_curve(runs["mixed", update, dts[-1]])
    ax[1].semilogy(t, np.maximum(e, 1e-12), style, lw=0.8, label=f"mixed, {update}, c_d = {dts[-1]:g}")
ax[1].axvline(37.3, color="gray", lw=0.5)
ax[1].text(37.6, 2e-9, "collapse", fontsize=8, color="gray")
ax[1].set_xlabel("t / t_i")
ax[1].set_ylabel("|E - E(0)| / (K + U + |W|)(0)")
ax[1].set_ylim(1e-9, 1e-2)
ax[1].legend(fontsize=8)
fig.suptitle("Top hat (N_g = 50, N_d = 500, and dark alone) with crossings and bounces at r_c")
fig.tight_layout()
figure = os.path.join(args.out, "dark_energy_order.png")
fig.savefig(figure, dpi=100)
ov.finish(c, figure)
