"""§3.1: resolution study of the pulsating polytrope, N_g = 125, 250, 500, 1000.

For each N and each of the first two modes: the eigenvalue of onion's discretised linear
adiabatic wave equation, the period measured from a run at 1% amplitude, and the energy error
over 20 periods. Checks the convergence orders they must show:
- the eigenvalues converge to the continuum at second order in 1/N (the scheme is second
  order in space): order from successive differences within 2 +/- 0.3;
- the energy error is first order in dt (eq 14 is first-order in time) and dt is
  proportional to 1/N (Courant), so it falls as 1/N: order within 1 +/- 0.2;
- at every N the measured period agrees with 2 pi/omega to 0.5%.
The same runs with [scheme] energy_update = "compatible" at N_g = 125, 250, 500 (issue 19; the
N_g = 1000 runs would cost three times the rest):
- its energy error is second order in dt, so it falls as 1/N^2: order within 2 +/- 0.2;
- the periods are the update's to choose no more than the paper's: within 0.5% of 2 pi/omega.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402

args = ov.arguments(__doc__)
here = os.path.dirname(os.path.abspath(__file__))
toml = os.path.join(here, "mode.toml")
sizes = [125, 250, 500, 1000]
compatible_sizes = sizes[:3]
rows = {1: [], 2: []}
compatible_rows = {1: [], 2: []}
for n in sizes:
    eigen = ov.modes(args.onion, toml, count=2, sets=[f"initial.n_shells={n}"])
    for k in (1, 2):
        omega = eigen["omega"][k - 1]
        period = 2 * np.pi / omega
        for update, table in (("paper", rows), ("compatible", compatible_rows)):
            if update == "compatible" and n not in compatible_sizes:
                continue
            run = ov.Run(ov.run(args.onion, toml, os.path.join(args.out, f"res_{update}_n{n}_mode{k}"),
                                [f"initial.n_shells={n}", f"polytrope.mode={k}",
                                 f"run.t_end={20.5 * period}", "output.snapshot_every=0",
                                 f"scheme.energy_update={update}"]))
            h = run.history
            measured, _ = ov.period_from_crossings(h["t"], h["r_out"])
            table[k].append((n, omega, period, measured, run.summary["energy_error"]))

c = ov.Checks("polytrope resolution study, N_g = 125 ... 1000 (§3.1)")
print(f"  {'mode':>4} {'N':>5} {'omega':>10} {'2pi/omega':>10} {'T run':>10} {'energy err':>11}")
for k in (1, 2):
    for n, omega, period, measured, err in rows[k]:
        print(f"  {k:>4} {n:>5} {omega:>10.6f} {period:>10.6f} {measured:>10.6f} {err:>11.3e}")
        c.within(f"mode {k}, N = {n}: measured period vs 2 pi/omega", measured, period, 0.005)
    om = np.array([r[1] for r in rows[k]])
    d = np.abs(np.diff(om))
    order_omega = np.log2(d[:-1] / d[1:])
    err = np.array([r[4] for r in rows[k]])
    order_err = np.log2(err[:-1] / err[1:])
    richardson = om[-1] + (om[-1] - om[-2]) / 3.0
    print(f"  mode {k}: eigenvalue orders {np.round(order_omega, 3)}, continuum (Richardson) "
          f"omega = {richardson:.6f}; energy-error orders {np.round(order_err, 3)}")
    for o in order_omega:
        c.within(f"mode {k}: eigenvalue convergence order", o, 2.0, 0.15)
    for o in order_err:
        c.within(f"mode {k}: energy-error convergence order", o, 1.0, 0.2)
    for n, omega, period, measured, err in compatible_rows[k]:
        print(f"  {k:>4} {n:>5} {omega:>10.6f} {period:>10.6f} {measured:>10.6f} {err:>11.3e}  compatible")
        c.within(f"mode {k}, N = {n}, compatible: measured period vs 2 pi/omega", measured, period, 0.005)
    err = np.array([r[4] for r in compatible_rows[k]])
    order_err = np.log2(err[:-1] / err[1:])
    print(f"  mode {k}, compatible: energy-error orders {np.round(order_err, 3)}")
    for o in order_err:
        c.within(f"mode {k}, compatible: energy-error convergence order", o, 2.0, 0.2)

fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
for k in (1, 2):
    n = np.array([r[0] for r in rows[k]])
    om = np.array([r[1] for r in rows[k]])
    richardson = om[-1] + (om[-1] - om[-2]) / 3.0
    ax[0].loglog(n, np.abs(om - richardson), "o-", label=f"mode {k}: |omega - omega_inf|")
    ax[1].loglog(n, [r[4] for r in rows[k]], "s-", label=f"mode {k}")
    ax[1].loglog([r[0] for r in compatible_rows[k]], [r[4] for r in compatible_rows[k]], "^--",
                 label=f"mode {k}, compatible")
ax[0].loglog(n, 0.5 * (n / n[0]) ** -2.0 * ax[0].get_lines()[0].get_ydata()[0] * 2, "k--", lw=0.8,
             label="N^-2")
ax[0].set_xlabel("N_g")
ax[0].set_ylabel("eigenvalue error")
ax[0].legend()
ax[1].loglog(n, rows[1][0][4] * (n / n[0]) ** -1.0, "k--", lw=0.8, label="N^-1")
ax[1].loglog(n[:3], compatible_rows[1][0][4] * (n[:3] / n[0]) ** -2.0, "k:", lw=0.8, label="N^-2")
ax[1].set_xlabel("N_g")
ax[1].set_ylabel("max energy error over 20 periods")
ax[1].legend()
fig.suptitle("Pulsating n = 1.5 polytrope: convergence with the number of shells")
fig.tight_layout()
figure = os.path.join(args.out, "polytrope_resolution.png")
fig.savefig(figure, dpi=100)
ov.finish(c, figure)
