"""§2.4: energy conservation of a pure dark-matter collapse with crossing, against r_c.

A top hat of 2,000 collisionless shells (reflect.toml: delta_i = 0.3, R_i = 1, r_outer = 2,
Hubble flow at t_i = 1) turns around at t = 19 (r_ta = 4.3 for the top hat), collapses at
t = 37 onto the hard reflecting sphere of radius r_c and relaxes, its shells crossing each other
freely, to t = 100. The paper: "Energy conservation degrades as r_c is decreased (because
shells rebound at higher velocities), but it is not difficult to find a value of r_c that (a)
yields excellent energy conservation and (b) is much smaller than other characteristic radii".

Energy error: max over the history of |E_tot - E_tot(0)| / (K + |W|)(0), E_tot = K + W with W
the potential energy of the shell system consistent with its forces (gravity/shells.hpp).
Runs at r_c = 0.3, 0.1, 0.03, 0.01 (7%, 2.3%, 0.7% and 0.23% of r_ta).

Checks: the error grows monotonically as r_c shrinks, by more than a factor 5 from r_c = 0.3
to 0.01; below 1e-3 ("excellent") for r_c >= 0.03; the floor at large r_c is the leapfrog's
c_d^2 error of the expansion phase, checked by the r_c = 0.3 run at c_d = 0.005, whose error
must be 3 to 5 times smaller (second order).
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402

args = ov.arguments(__doc__)
here = os.path.dirname(os.path.abspath(__file__))
toml = os.path.join(here, "reflect.toml")
R_TA = 1.3 / 0.3  # turnaround radius of the top hat edge, r_i (1 + delta) / delta

radii = [0.3, 0.1, 0.03, 0.01]
runs = {rc: ov.Run(ov.run(args.onion, toml, os.path.join(args.out, f"rc{rc:g}"), [f"dark.r_c={rc}"]))
        for rc in radii}
fine = ov.Run(ov.run(args.onion, toml, os.path.join(args.out, "rc0.3_fine"),
                     ["dark.r_c=0.3", "scheme.c_dyn=0.005"]))


def error_curve(run):
    h = run.history
    scale = h["E_kin"][0] + abs(h["E_pot"][0])
    return h["t"], np.abs(h["E_tot"] - h["E_tot"][0]) / scale


errors = {rc: float(np.max(error_curve(r)[1])) for rc, r in runs.items()}
err_fine = float(np.max(error_curve(fine)[1]))

c = ov.Checks("pure dark-matter collapse with crossing: energy error against r_c (§2.4)")
values = [errors[rc] for rc in radii]
c.true("error grows monotonically as r_c shrinks (0.3, 0.1, 0.03, 0.01)",
       all(b > a for a, b in zip(values, values[1:])), ", ".join(f"{v:.2e}" for v in values))
c.less("error(r_c = 0.3) / error(r_c = 0.01) < 1/5", errors[0.3] / errors[0.01], 0.2)
for rc in (0.3, 0.1, 0.03):
    c.less(f"error at r_c = {rc:g} (r_c / r_ta = {rc / R_TA:.3f})", errors[rc], 1e-3)
ratio = errors[0.3] / err_fine
c.true("floor at r_c = 0.3 is second order in c_d: error(0.01) / error(0.005) in [3, 5]",
       3 <= ratio <= 5, f"{ratio:.2f}")
for rc in radii:
    s = runs[rc].summary
    print(f"  r_c = {rc:<5g}: energy error {errors[rc]:.3e} (summary {s['energy_error']:.3e}), "
          f"{s['steps']} steps, {s['wall_seconds']:.2f} s")
print(f"  r_c = 0.3, c_d = 0.005: energy error {err_fine:.3e}")

fig, ax = plt.subplots(1, 2, figsize=(12, 4.8))
for rc in radii:
    t, e = error_curve(runs[rc])
    ax[0].semilogy(t, np.maximum(e, 1e-12), lw=0.8, label=f"r_c = {rc:g}")
ax[0].axvline(37.3, color="gray", lw=0.5)
ax[0].text(38, 2e-7, "top hat reaches the centre", fontsize=8, color="gray")
ax[0].set_xlabel("t / t_i")
ax[0].set_ylabel("|E - E(0)| / (K + |W|)(0)")
ax[0].set_ylim(1e-8, 1e-1)
ax[0].legend()
ax[1].loglog(radii, values, "o-", label="c_d = 0.01")
ax[1].loglog([0.3], [err_fine], "s", label="c_d = 0.005")
ax[1].axhline(1e-3, color="r", lw=0.6, label="1e-3")
ax[1].set_xlabel("r_c (top hat r_ta = 4.3)")
ax[1].set_ylabel("max energy error to t = 100 t_i")
ax[1].legend()
fig.suptitle("Pure dark top hat, N_d = 2,000, crossing and reflection at r_c: energy error against r_c")
fig.tight_layout()
figure = os.path.join(args.out, "dark_reflect.png")
fig.savefig(figure, dpi=100)
ov.finish(c, figure)
