"""Isobaric cooling through the energy integrators: the work path, against the exact answer.

A parcel at n_H = 1 cm^-3 and T0 = 1e5 K cools at constant pressure p0 to 1.1e4 K
(`onion parcel --mode isobaric`): each step compresses it to the density at which its energy
at the start of the step has pressure p0, rho^{n+1} = p0 / ((gamma - 1) u^n), with the work
of eq (14) at the pressure of the start of the step, w = -p^n (1/rho^{n+1} - 1/rho^n) (as the
step loop hands w to the integrators). At constant pressure the first law gives
gamma du/dt = (Gamma - Lambda)/rho, so the time to cool from u0 to u is exactly

    t(u) = int_x^x0 gamma rho(u') u' / (Lambda - Gamma)(rho(u'), u') dx',  rho(u) = p0 / ((gamma - 1) u),

a quadrature of the table's net rate (energy_common.py). Without a UV background the net rate
is n_H^2 times a function of u alone, so one cooling curve serves every density on the path:
checked, between n_H = 1 and 1e3 cm^-3, to 1e-12.

The compression lags the cooling by one step, as a hydro code's does, so every integrator is
first order in dt here, the stiff ones included: this is the coupling error that the step
loop will carry, not the integrators' (validation energy_isochoric measures theirs).
Measured, against dt/t_cool (the largest over steps of dt over the least exact cooling time
along it): the curve T(t) above 2e4 K measured along t and the time to reach 2e4 K
(interpolated between the rows around it), relative to t(2e4 K), as in isochoric.py; and the
largest departure of the pressure from p0. explicit steps by eq (21), c_c = 0.1 ... 0.0125;
cvode and arkode-imex by fixed steps of 4e-3 ... 5e-4 initial cooling times (dt/t_cool
0.6 ... 0.07).

Checks, and why these limits:
- the reference's change from 2000 to 4000 points per decade below 1e-7 (a hundredth of the
  smallest error checked);
- first order for every integrator: the slope of log(curve error) against the log of what
  sets the step (c_c for explicit, dt/t_cool0 for the stiff solvers) within 0.1 of 1 (the
  O(dt^2) remainder at dt/t_cool <= 0.6);
- the energy budget, u + e_rad - work = u0, to rounding (1e-12 u0) at every row: the work
  path reaches the integrators, and their radiated energy accounts for the rest.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import energy_common as ec  # noqa: E402
from energy_common import np, ov  # noqa: E402
from onion_validation import plt  # noqa: E402

args = ov.arguments(__doc__)
checks = ov.Checks("isobaric cooling: energy integrators (with the P dV work) against the exact t(T)")
NH, T0, T_END, T_MARK = 1.0, 1e5, 1.1e4, 2e4
C_COOL = [0.1, 0.05, 0.025, 0.0125]
DT = [4e-3, 2e-3, 1e-3, 5e-4]
RTOL, ATOL = 1e-6, 1e-8
G = ec.GAMMA


def run(integrator, extra, name):
    a = ["--nH", repr(NH), "--T-start", repr(T0), "--T-end", repr(T_END), "--mode", "isobaric",
         "--integrator", integrator, "--rtol", repr(RTOL), "--atol", repr(ATOL)] + extra
    return ec.Parcel(args.onion, a, os.path.join(args.out, name))


runs = {"explicit": [run("explicit", ["--dt", "1e9", "--set", f"scheme.c_cool={c}"],
                         f"explicit_{c:g}.csv") for c in C_COOL]}
for integrator in ["cvode", "arkode-imex"]:
    runs[integrator] = [run(integrator, ["--dt", repr(X)], f"{integrator}_{X:g}.csv") for X in DT]
first = runs["explicit"][0]
rho0, u0 = first["rho"][0], first["u"][0]
p0 = (G - 1.0) * rho0 * u0


def isobaric_reference(per_dex):
    c = ec.curve(args.onion, args.out, NH, per_dex, f"curve_{per_dex}.csv")

    def g(u, lam):  # dt/dx = gamma rho u / (n_H(rho)^2 lam), rho = p0 / ((gamma - 1) u)
        rho = p0 / ((G - 1.0) * u)
        n_H = ec.X_H * rho / ec.M_P
        return G * rho * u / (n_H**2 * lam)

    return ec.Reference(c, g), c


ref, c1 = isobaric_reference(4000)
coarse, _ = isobaric_reference(2000)
dense = ec.curve(args.onion, args.out, 1e3, 4000, "curve_1e3.csv")
same = np.max(np.abs(dense["net_table"] / c1["net_table"] - 1))  # both per n_H^2
checks.less("net rate / n_H^2 the same at n_H = 1 and 1e3 (one curve serves the path)", same, 1e-12)
x0 = np.log(u0)
x_mark = ref.x_at(T_MARK, x0)
t_mark = ref.time(x_mark, x0)
checks.less("reference t(2e4 K), change from 2000 to 4000 points per decade",
            abs(coarse.time(coarse.x_at(T_MARK, x0), x0) / t_mark - 1), 1e-7)

# dt/t_cool along the path: t_cool = rho u / Lambda at the path's density, = g / gamma.
t_cool = lambda x: ref.g(x) / G  # noqa: E731
results = {}
budget = 0.0
parameter = {"explicit": C_COOL, "cvode": DT, "arkode-imex": DT}  # dt is proportional to these
for integrator, parcels in runs.items():
    rows = []
    for p in parcels:
        rows.append((ec.step_over_tcool(p, ref, t_cool), ec.curve_error(p, ref, t_mark, T_MARK),
                     abs(ec.error_at(p, ref, T_MARK, t_mark)),
                     np.max(np.abs((G - 1.0) * p["rho"] * p["u"] / p0 - 1)), p.stats["rate_evals"]))
        budget = max(budget, np.max(np.abs(p["u"] + p["e_rad"] - p["work"] - u0)) / u0)
    results[integrator] = rows
    steps = np.array([r[0] for r in rows])
    for k, what in ((1, "curve"), (2, "time to 2e4 K"), (3, "pressure")):
        order = np.polyfit(np.log(parameter[integrator]), np.log([r[k] for r in rows]), 1)[0]
        print(f"  {integrator}: {what} errors {' '.join(f'{r[k]:.3e}' for r in rows)} at dt/t_cool "
              f"{' '.join(f'{s:.3g}' for s in steps)}: order {order:.3f}")
        if k == 1:
            checks.within(f"{integrator}: order of the curve error in dt", order, 1.0, 0.1)
    print(f"  {integrator}: rate evaluations {' '.join(str(r[4]) for r in rows)}")
checks.less("energy budget: max |u + e_rad - work - u0| / u0 over every row", budget, 1e-12)

fig, ax = plt.subplots(1, 3, figsize=(15, 4.8))
colors = {"explicit": "C3", "cvode": "C0", "arkode-imex": "C2"}
xs = np.linspace(ref.x_at(T_END, x0), x0, 2000)
ax[0].plot(ref.time(xs, x0) / t_mark, ref.T(xs), "k-", lw=1, label="exact (quadrature)")
for integrator, m in zip(colors, ["x", "o", "+"]):
    p = runs[integrator][0]
    every = max(1, len(p["t"]) // 60)  # rows enough to see, not a solid line
    ax[0].plot(p["t"][::every] / t_mark, p["T"][::every], m, ms=5, mfc="none",
               color=colors[integrator],
               label=f"{integrator}, dt/t_cool = {results[integrator][0][0]:.2g}")
ax[0].set_yscale("log")
ax[0].set_xlabel("t / t(2e4 K)")
ax[0].set_ylabel("T [K]")
ax[0].legend(fontsize=8)
ax[0].set_title(f"n_H0 = {NH:g} cm^-3, T0 = {T0:g} K, constant pressure", fontsize=10)
for a, k, what in [(ax[1], 1, "curve T(t) above 2e4 K: max |t - t_exact(T)| / t(2e4 K)"),
                   (ax[2], 3, "max |p / p0 - 1|")]:
    for (integrator, rows), style in zip(results.items(), ["o-", "s--", "+-"]):
        a.loglog([r[0] for r in rows], [r[k] for r in rows], style, mfc="none", ms=7,
                 color=colors[integrator], label=integrator)
    s = np.array([0.02, 0.2])
    a.loglog(s, results["explicit"][-1][k] * s / s[0] * 0.5, "k:", lw=1, label="first order")
    a.set_xlabel("dt / t_cool (largest over steps)")
    a.set_title(what, fontsize=10)
    a.legend(fontsize=8)
fig.suptitle("Isobaric cooling: the compression lags the cooling by a step, first order for "
             "every integrator (cvode and arkode-imex coincide)", fontsize=11)
fig.tight_layout()
figure = os.path.join(args.out, "energy_isobaric.png")
fig.savefig(figure, dpi=100)
ov.finish(checks, figure)
