"""Isochoric cooling through the energy integrators (design.md §1; §2.2-2.4), against the
exact answer.

A parcel of primordial gas at fixed density (`onion parcel`, the default [cooling] table, no
UV background) cools from T0 = 1e7, 1e6 and 1e5 K to 1.1e4 K at n_H = 1e-3, 1 and 1e3 cm^-3.
At fixed density du/dt = (Gamma - Lambda)/rho, so the time to cool from u0 to u is exactly

    t(u) = int_u^u0 rho du' / (Lambda - Gamma) = int_x^x0 t_cool dx',   x = ln u,

a quadrature of the same table's net rate, from `onion cooling-curve` at 4000 temperatures
per decade (energy_common.py); no ODE solver is involved. Its own error is estimated by the
change of t(2e4 K) from 2000 to 4000 points per decade.

Measured, for each integrator and step:
- the curve T(t), measured along t (the exact curve falls from 1e5 to 2e4 K in a thousandth
  of its cooling time, so the error of T at a given t says little): the largest
  |t_k - t(u_k)| over the rows with T >= 2e4 K, relative to t(2e4 K). (Below 2e4 K the cooling
  slows towards the 1e4 K edge, t(u) steepens, and a small error in u is a large one in t.)
- the time to reach 2e4 K, relative: for explicit, whose rows are dense (a step is c_c t_cool),
  the curve's error interpolated to 2e4 K; for the stiff solvers, whose steps may span the
  whole cooling, from a run stopped at the exact t(2e4 K) (--t-stop): t(u_final) - t(2e4 K);
- against dt/t_cool: the largest over steps of dt over the least exact cooling time along it.
  explicit steps by eq (21), dt = c_c t_cool, c_c = 0.4 ... 0.0125; cvode and arkode-imex by a
  fixed dt = 1e-3 ... 10 initial cooling times, up to 1e4 times the least cooling time.

Checks, and why these limits:
- the reference's change with resolution below 1e-7, a tenth of rtol = 1e-6, the finest
  tolerance the other checks rest on;
- explicit (eq 14) is first order: the slope of log(curve error) against log c_c over
  c_c = 0.1 ... 0.0125 within 0.1 of 1 (the O(c_c^2) remainder). (The error of the time to
  2e4 K alone is printed, not checked: from 1e5 K its first-order term nearly cancels at
  2e4 K, the early and the late stretches of the explicit curve balancing there.)
- cvode and arkode-imex (rtol 1e-6, atol 1e-8) below what their error control guarantees, at
  every step: an error du made at one internal step shifts the rest of the curve in time by
  du / |du/dt| (the equation is autonomous), and the error test holds du below
  rtol u + atol_rel u0, so N internal steps shift it by at most
  N (rtol max t_cool + atol_rel u0 max(t_cool / u)) over the path (N from the solver's count);
- tolerance proportionality, at the longest step: rtol and atol 100 times smaller make the
  error of the time to 2e4 K at least 10 times smaller (it is the solver's, controlled by its
  tolerance, not a property of the step);
- the radiated energy e_rad = u0 - u to rounding (1e-12 u0), at every row.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import energy_common as ec  # noqa: E402
from energy_common import np, ov  # noqa: E402
from onion_validation import plt  # noqa: E402

args = ov.arguments(__doc__)
checks = ov.Checks("isochoric cooling: energy integrators against the exact t(T)")
DENSITIES = [1e-3, 1.0, 1e3]
T0S = [1e7, 1e6, 1e5]
T_END, T_MARK = 1.1e4, 2e4
RTOL, ATOL = 1e-6, 1e-8
C_COOL = [0.4, 0.2, 0.1, 0.05, 0.025, 0.0125]
DT = [1e-3, 1e-2, 0.1, 1.0, 10.0]
STIFF = ["cvode", "arkode-imex"]


def isochoric_reference(nH, per_dex):
    c = ec.curve(args.onion, args.out, nH, per_dex, f"curve_{nH:g}_{per_dex}.csv")
    rho = ec.rho_of(nH)
    return ec.Reference(c, lambda u, lam: rho * u / (lam * nH**2))  # t_cool


def run(nH, T0, integrator, extra, name):
    a = ["--nH", repr(nH), "--T-start", repr(T0), "--T-end", repr(T_END), "--integrator", integrator,
         "--rtol", repr(RTOL), "--atol", repr(ATOL)] + extra
    return ec.Parcel(args.onion, a, os.path.join(args.out, name))


def stiff_bound(p, ref, x0, x_low, t_scale, rtol, atol):
    """N (rtol max t_cool + atol u0 max(t_cool / u)) / t_scale over x_low..x0 (docstring)."""
    xs = ref.x[(ref.x >= x_low) & (ref.x <= x0)]
    t_cool = ref.g(xs)
    worst = rtol * np.max(t_cool) + atol * np.exp(x0) * np.max(t_cool / np.exp(xs))
    return p.stats["steps"] * worst / t_scale


results = []  # (integrator, nH, T0, dt/t_cool, curve error, time error, rate evaluations)
curves = {}
budget = 0.0
for nH in DENSITIES:
    ref = isochoric_reference(nH, 4000)
    coarse = isochoric_reference(nH, 2000)
    for T0 in T0S:
        tag = f"n_H = {nH:g}, T0 = {T0:g} K"
        # explicit: eq (21) sets the step, c_c t_cool (the fixed step is made too long to bind).
        explicit = [run(nH, T0, "explicit", ["--dt", "1e9", "--set", f"scheme.c_cool={c}"],
                        f"explicit_{nH:g}_{T0:g}_{c:g}.csv") for c in C_COOL]
        x0 = np.log(explicit[0]["u"][0])  # u(T0), the same in every run
        x_mark = ref.x_at(T_MARK, x0)
        t_mark = ref.time(x_mark, x0)
        change = abs(coarse.time(coarse.x_at(T_MARK, x0), x0) / t_mark - 1)
        checks.less(f"{tag}: reference t(2e4 K), change from 2000 to 4000 points per decade",
                    change, 0.1 * RTOL)

        errors, curve_errors = [], []
        for c, p in zip(C_COOL, explicit):
            e_mark = ec.error_at(p, ref, T_MARK, t_mark)
            errors.append(abs(e_mark))
            curve_errors.append(ec.curve_error(p, ref, t_mark, T_MARK))
            results.append(("explicit", nH, T0, ec.step_over_tcool(p, ref, ref.g),
                            curve_errors[-1], abs(e_mark), p.stats["rate_evals"]))
            budget = max(budget, np.max(np.abs(p["e_rad"] + p["u"] - p["u"][0])) / p["u"][0])
            if nH == 1.0 and T0 == 1e7 and c == 0.1:
                curves["explicit, c_c = 0.1"] = p
        fine = np.array(C_COOL) <= 0.1
        order = {}
        for what, e in (("curve", curve_errors), ("time to 2e4 K", errors)):
            order[what] = np.polyfit(np.log(np.array(C_COOL)[fine]), np.log(np.array(e)[fine]), 1)[0]
            print(f"  {tag}: explicit, {what} errors at c_c = {C_COOL}: "
                  f"{' '.join(f'{v:.3e}' for v in e)}; order {order[what]:.3f}")
        checks.within(f"{tag}: explicit, order of the curve error in c_c", order["curve"], 1.0, 0.1)

        # The stiff solvers at fixed steps, up to 1e4 times the cooling time.
        for integrator in STIFF:
            for X in DT:
                name = f"{integrator}_{nH:g}_{T0:g}_{X:g}"
                p = run(nH, T0, integrator, ["--dt", repr(X)], name + ".csv")
                stop = run(nH, T0, integrator, ["--dt", repr(X), "--t-stop", repr(t_mark)],
                           name + "_stop.csv")
                e_curve = ec.curve_error(p, ref, t_mark, T_MARK)  # nan: no row in between
                e_mark = abs(ref.time(np.log(stop["u"][-1]), x0) / t_mark - 1)
                ratio = ec.step_over_tcool(p, ref, ref.g)
                results.append((integrator, nH, T0, ratio, e_curve, e_mark, p.stats["rate_evals"]))
                bound_curve = stiff_bound(p, ref, x0, x_mark, t_mark, RTOL, ATOL)
                bound_mark = stiff_bound(stop, ref, x0, x_mark, t_mark, RTOL, ATOL)
                if np.isfinite(e_curve):
                    checks.less(f"{tag}: {integrator}, dt = {X:g} t_cool0 (dt/t_cool {ratio:.3g}), "
                                f"curve error / its bound", e_curve / bound_curve, 1.0)
                checks.less(f"{tag}: {integrator}, dt = {X:g} t_cool0, time-to-2e4 K error "
                            f"{e_mark:.2e} / its bound", e_mark / bound_mark, 1.0)
                budget = max(budget, np.max(np.abs(p["e_rad"] + p["u"] - p["u"][0])) / p["u"][0])
                if nH == 1.0 and T0 == 1e7 and X == 0.1:
                    curves[f"{integrator}, dt = 0.1 t_cool0"] = p
            # Tolerance proportionality at the longest step.
            tight = ec.Parcel(args.onion, ["--nH", repr(nH), "--T-start", repr(T0), "--integrator",
                                           integrator, "--rtol", repr(RTOL / 100), "--atol",
                                           repr(ATOL / 100), "--dt", repr(DT[-1]), "--t-stop",
                                           repr(t_mark)],
                              os.path.join(args.out, f"{integrator}_{nH:g}_{T0:g}_tight.csv"))
            e_tight = abs(ref.time(np.log(tight["u"][-1]), x0) / t_mark - 1)
            e_loose = [r[5] for r in results if r[:3] == (integrator, nH, T0)][-1]
            print(f"  {tag}: {integrator} at dt = {DT[-1]:g} t_cool0: time-to-2e4 K error "
                  f"{e_loose:.2e} (rtol 1e-6), {e_tight:.2e} (rtol 1e-8)")
            checks.less(f"{tag}: {integrator}, error at rtol 1e-8 / error at rtol 1e-6",
                        e_tight / e_loose, 0.1)
checks.less("radiated energy: max |e_rad + u - u0| / u0 over every row", budget, 1e-12)

# Summary lines: the worst errors of each integrator, and its work.
for integrator in ["explicit"] + STIFF:
    rows = [r for r in results if r[0] == integrator]
    print(f"  {integrator}: dt/t_cool {min(r[3] for r in rows):.3g} ... {max(r[3] for r in rows):.3g}; "
          f"largest curve error {max(r[4] for r in rows):.2e}, time-to-2e4 K error "
          f"{max(r[5] for r in rows):.2e}; rate evaluations {min(r[6] for r in rows)} ... "
          f"{max(r[6] for r in rows)}")
for c, e in zip(C_COOL, [r[5] for r in results if r[0] == "explicit" and r[1:3] == (1.0, 1e7)]):
    print(f"  explicit, n_H = 1, T0 = 1e7 K, c_c = {c:g}: time-to-2e4 K error {e:.3e}")

# Figure: the curve, the two errors and the work against dt/t_cool.
fig, ax = plt.subplots(2, 2, figsize=(12, 9))
colors = {"explicit": "C3", "cvode": "C0", "arkode-imex": "C2"}
markers = {1e7: "o", 1e6: "s", 1e5: "^"}
ref = isochoric_reference(1.0, 4000)
x0 = np.log(curves["explicit, c_c = 0.1"]["u"][0])
t_mark = ref.time(ref.x_at(T_MARK, x0), x0)
xs = np.linspace(ref.x_at(T_END, x0), x0, 2000)
a = ax[0, 0]
a.plot(ref.time(xs, x0) / t_mark, ref.T(xs), "k-", lw=1, label="exact (quadrature)")
for (label, p), m in zip(curves.items(), ["x", "o", "+"]):
    a.plot(p["t"] / t_mark, p["T"], m, ms=5, mfc="none", color=colors[label.split(",")[0]],
           label=label)
a.set_yscale("log")
a.set_xlabel("t / t(2e4 K)")
a.set_ylabel("T [K]")
a.set_title("n_H = 1 cm^-3, T0 = 1e7 K")
a.legend(fontsize=8)
for a, col, what in [(ax[0, 1], 5, "time to reach 2e4 K, relative error"),
                     (ax[1, 0], 4, "curve T(t) above 2e4 K: max |t - t_exact(T)| / t(2e4 K)"),
                     (ax[1, 1], 6, "net-rate evaluations per run")]:
    for integrator in colors:
        for T0 in T0S:
            for nH in DENSITIES:
                rows = sorted((r for r in results if r[:3] == (integrator, nH, T0)),
                              key=lambda r: r[3])
                a.loglog([r[3] for r in rows], [r[col] for r in rows], markers[T0],
                         color=colors[integrator], mfc="none", ls="-", lw=0.6)
    if col != 6:
        a.axhline(RTOL, color="gray", ls="--", lw=0.8)
        a.text(2e-2, RTOL * 1.5, "rtol", color="gray", fontsize=8)
    a.set_xlabel("dt / t_cool (largest over steps)")
    a.set_title(what, fontsize=10)
handles = [plt.Line2D([], [], color=c, lw=2, label=i) for i, c in colors.items()]
handles += [plt.Line2D([], [], color="k", marker=m, mfc="none", ls="", label=f"T0 = {T0:g} K")
            for T0, m in markers.items()]
ax[1, 1].legend(handles=handles, fontsize=8, loc="upper right", ncol=2)
fig.suptitle("Isochoric cooling from T0 to 1.1e4 K at n_H = 1e-3, 1, 1e3 cm^-3 (the three "
             "coincide: Lambda ~ n_H^2); rtol = 1e-6")
fig.tight_layout()
figure = os.path.join(args.out, "energy_isochoric.png")
fig.savefig(figure, dpi=100)
ov.finish(checks, figure)
