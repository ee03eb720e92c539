"""§3.3, Fig 5: pressureless collapse of a top hat onto a black hole, against the cycloids.

A top hat of collisionless shells (delta_i = 0.3, R_i = 1, Hubble flow, t_i = 1; blackhole.toml)
collapses onto a central point mass that absorbs every shell reaching r_c. Without crossing,
each shell keeps its interior mass M and follows its cycloid (cycloid.py), computed here from
the shell's initial r, v and M. At t = 464 the collapsed mass is about five times the top-hat
mass, so the profiles are in the self-similar regime of Bertschinger (1985).

Profiles in the units of eqs (30)-(33): lambda = r / r_ta, V = v t / r_ta, M = m / (4/3 pi
rho_H r_ta^3), with r_ta the radius of the shell turning around at t (from the exact solution)
and rho_H = 1 / (6 pi t^2). The exact curves V(lambda), M(lambda) come from 200,000 exact
shells; the errors, as in Fig 5c-d, are those of the numerical profile at fixed lambda: the
velocity error scaled to v_H(lambda = 1) (V_H = 2/3), the mass error relative, over
0.05 <= lambda <= 3 (inside 0.05, seven times r_c, the shells are about to be absorbed).

Why the errors are what they are: with each shell at the midpoint in mass of its slice, its M
is exact, so there is no discreteness error and the profile error does not depend on N_d
(checked at N_d = 1,000, 3,000, 10,000: the same within a factor 2; N_d only samples the
curve). What remains is the truncation error of the leapfrog (eqs 16-17 with eq 12), and
nothing else: replaying onion's own sequence of dt (/history/dt) on one shell of constant M
in a few lines of Python gives its final r and v to the last digit; the cycloids agree with
an ODE integration (DOP853, rtol 1e-12) to 1e-11; the first kick is a half kick (dt^{-1/2} =
0) and the snapshot velocities are brought to t^n (v^{n+1/2} - a^{n+1} dt^{n+1/2} / 2), so
r and v are compared at the same time; a time-symmetric choice of dt (dt from the mean of
eq 19 at both ends of the step, iterated) changes the error by 3%, not its size.

The error is made in the early expansion and then amplified. The leapfrog conserves, for a
fixed dt = h, a modified energy E + h^2 G(r, v) rather than E; in the Hubble flow eq (19)
gives h = 0.029 t at c_d = 0.01, so h grows as t and each change of h hands part of h^2 G to
E: a secular drift that leaves a Hubble-flow shell more bound by 3.5e-4 of M/r_i (measured
on one shell; by that estimate a quarter from the start and the rest from the growth of h;
60% of it by t = 4 t_i). The outer shells are
bound by only delta-bar (M/r) ~ 0.3/64 (M/r) at r_i = 4, so their binding energy is off by
several per cent; like any perturbation of the Hubble flow this grows as t^(2/3): an outer
shell is off by 8e-5 in r at t = 4, 4e-4 at t = 32 and 2.7e-3 at t = 464, and the shells now
turning around collapse early. The error falls as c_d^2 (order 1.98-1.99 over c_d = 0.02 to
0.0025) and grows with the time of the comparison, which the paper does not give. At the
time used here (five top-hat masses collapsed) the paper's "better than 0.5%" needs
c_d <= 0.0053 for V (0.0085 for M): at its c_d = 0.01 eqs (16)-(19) give 1.8% and 0.7%, and
measuring lambda with each solution's own r_ta (eq 30) still leaves 1.0% and 0.6%.

Checks: the paper's "better than 0.5%" (max |dV| / V_H(1) and max |dM| / M over
0.05 <= lambda <= 3) at c_d = 0.005, N_d = 10,000; second-order convergence in c_d (the
slope of log error against log c_d over c_d = 0.02, 0.01, 0.005, 0.0025 within 2 +- 0.1,
which covers the local orders 1.90-2.03 measured); at the paper's c_d = 0.01, the error that
second order predicts from the finest run, 16 times that at c_d = 0.0025, within 10% (the
spread of the measured ratios per halving, 3.7-4.1, about 4): an error at c_d = 0.01 that is
not this truncation error fails; independence of N_d; the collapsed mass above four top-hat
masses; total mass (shells + central point mass) conserved to 1e-12.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cycloid  # noqa: E402
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402

args = ov.arguments(__doc__)
here = os.path.dirname(os.path.abspath(__file__))
toml = os.path.join(here, "blackhole.toml")
DELTA, R_I, T_I, R_OUT, R_C = 0.3, 1.0, 1.0, 4.0, 0.5
H_I = 2.0 / (3.0 * T_I)
A_H = 2.0 / (9.0 * T_I**2)  # (4 pi / 3) rho_H(t_i)
LAMBDA_RANGE = (0.05, 3.0)


def enclosed(r):
    return A_H * (r**3 + DELTA * np.minimum(r, R_I) ** 3)


# The exact solution on a fine Lagrangian grid (equal steps in mass, as the shells).
m_grid = np.linspace(enclosed(R_C), enclosed(R_OUT), 200001)[1:]
r_grid = np.where(m_grid <= A_H * (1 + DELTA) * R_I**3, np.cbrt(m_grid / (A_H * (1 + DELTA))),
                  np.cbrt(m_grid / A_H - DELTA * R_I**3))
A_g, B_g, t0_g = cycloid.cycloid(r_grid, H_I * r_grid, m_grid, T_I)


def exact_profile(t):
    """r_ta and the exact curves (lambda, V, M) at t, outside the collapsed core."""
    t_ta = t0_g + np.pi * B_g
    r_ta = float(np.interp(t, t_ta, 2.0 * A_g))
    r, v, gone = cycloid.position(A_g, B_g, t0_g, t)
    keep = ~gone
    lam = r[keep] / r_ta
    order = np.argsort(lam)
    return r_ta, lam[order], (v[keep] * t / r_ta)[order], (m_grid[keep] / (A_H * T_I**2 / t**2 * r_ta**3))[order]


def measure(n_shells, c_dyn=0.01, name=None):
    folder = os.path.join(args.out, name or f"n{n_shells}_c{c_dyn:g}")
    run = ov.Run(ov.run(args.onion, toml, folder,
                        [f"dark.n_shells={n_shells}", f"scheme.c_dyn={c_dyn}"]))
    d0, d = run.snapshot(0, "dark"), run.snapshot(-1, "dark")
    t = float(run.times[-1])
    r_ta, lam_x, V_x, M_x = exact_profile(t)
    scale_m = A_H * T_I**2 / t**2 * r_ta**3
    lam, V, M = d["r"] / r_ta, d["v"] * t / r_ta, d["m_int"] / scale_m
    sel = (lam >= LAMBDA_RANGE[0]) & (lam <= LAMBDA_RANGE[1])
    dV = (V - np.interp(lam, lam_x, V_x)) / (2.0 / 3.0)
    dM = (M - np.interp(lam, lam_x, M_x)) / np.interp(lam, lam_x, M_x)
    mass = d["m"].sum() + run.summary["core_mass"]
    return {
        "run": run, "c_dyn": c_dyn, "t": t, "r_ta": r_ta, "lam": lam, "V": V, "M": M, "sel": sel,
        "dV": float(np.max(np.abs(dV[sel]))), "dM": float(np.max(np.abs(dM[sel]))),
        "dV_all": dV, "dM_all": dM, "exact": (lam_x, V_x, M_x),
        "n": n_shells, "wall": run.summary["wall_seconds"],
        "mass": mass, "m0": d0["m"].sum(), "steps": run.summary["steps"],
        "collapsed": run.summary["core_mass"] / enclosed(R_I),
    }


main = measure(10000, name="main")
coarse_dt = measure(10000, 0.02)
fine_dt = measure(10000, 0.005)
finest_dt = measure(10000, 0.0025)
few = [measure(n) for n in (1000, 3000)]
study = [coarse_dt, main, fine_dt, finest_dt]

c = ov.Checks("pressureless collapse onto a black hole (§3.3, Fig 5), N_d = 10,000")
c.less("top-hat mass / collapsed mass < 1/4 (self-similar regime)", 1.0 / main["collapsed"], 0.25)
c.less("c_d = 0.005: max |dV| / V_H(1) over 0.05 <= lambda <= 3", fine_dt["dV"], 5e-3)
c.less("c_d = 0.005: max |dM| / M over 0.05 <= lambda <= 3", fine_dt["dM"], 5e-3)
for what in ("dV", "dM"):
    order = np.polyfit(np.log([f["c_dyn"] for f in study]), np.log([f[what] for f in study]), 1)[0]
    c.within(f"{what}: order of convergence in c_d (0.02 to 0.0025)", order, 2.0, 0.05)
    predicted = finest_dt[what] * (main["c_dyn"] / finest_dt["c_dyn"]) ** 2
    c.within(f"c_d = 0.01 (paper): {what} = second-order prediction 16 x {what}(c_d = 0.0025) "
             f"= {predicted:.2e}", main[what], predicted, 0.1)
spread = max(f["dV"] for f in few + [main]) / min(f["dV"] for f in few + [main])
c.true("dV independent of N_d = 1e3, 3e3, 1e4 (within a factor 2)", spread <= 2.0, f"{spread:.2f}")
m_init = main["m0"] + enclosed(R_C)
c.less("mass conservation |shells + core - M(t_i)| / M", abs(main["mass"] - m_init) / m_init, 1e-12)
print(f"  t = {main['t']:.1f}, r_ta = {main['r_ta']:.2f}, collapsed mass = {main['collapsed']:.2f} "
      f"top-hat masses")
for what, limit in (("dV", 5e-3), ("dM", 5e-3)):
    print(f"  {what} < 0.5% needs c_d <= {main['c_dyn'] * np.sqrt(limit / main[what]):.4f} "
          f"(second order from c_d = 0.01)")
for f in few + study:
    print(f"  N_d = {f['n']}, c_d = {f['c_dyn']:g}: max dV/V_H(1) = {f['dV']:.2e}, "
          f"max dM/M = {f['dM']:.2e}, {f['steps']} steps, {f['wall']:.1f} s")

fig, ax = plt.subplots(2, 2, figsize=(11, 8.5), sharex=True)
lam_x, V_x, M_x = main["exact"]
pts = np.geomspace(0.03, 3.0, 28)
order = np.argsort(main["lam"])
lam, V, M = main["lam"][order], main["V"][order], main["M"][order]
ax[0, 0].plot(lam, V, "-", lw=1.2, label="onion, N_d = 10,000")
ax[0, 0].plot(pts, np.interp(pts, lam_x, V_x), "o", ms=4, mfc="none", color="k", label="exact (cycloids)")
ax[0, 0].plot(lam_x, 2.0 / 3.0 * lam_x, "--", color="gray", label="unperturbed Hubble flow")
ax[0, 0].set_ylabel("V = v t / r_ta")
ax[0, 0].set_ylim(-10, 2.5)
ax[0, 0].legend()
ax[0, 1].plot(lam, M, "-", lw=1.2, label="onion")
ax[0, 1].plot(pts, np.interp(pts, lam_x, M_x), "o", ms=4, mfc="none", color="k", label="exact")
ax[0, 1].plot(lam_x, lam_x**3, "--", color="gray", label="Hubble flow, M = lambda^3")
ax[0, 1].set_ylabel("M = m / (4/3 pi rho_H r_ta^3)")
ax[0, 1].set_ylim(0, 1.1 * M.max())
ax[0, 1].legend()
for f, style in ((coarse_dt, ":"), (main, "-"), (fine_dt, "--"), (finest_dt, "-.")):
    o = np.argsort(f["lam"])
    ax[1, 0].plot(f["lam"][o], 100 * f["dV_all"][o], style, lw=0.8)
    ax[1, 1].plot(f["lam"][o], 100 * f["dM_all"][o], style, lw=0.8)
for a in ax[1]:
    a.axhline(0.5, color="r", lw=0.6)
    a.axhline(-0.5, color="r", lw=0.6)
    a.axvline(LAMBDA_RANGE[0], color="gray", lw=0.5)
    a.set_xlabel("lambda = r / r_ta")
    a.set_ylim(-2.0, 2.0)
ax[1, 0].set_ylabel("velocity error dV / V_H(1), %")
ax[1, 1].set_ylabel("mass error dM / M, %")
ax[1, 0].legend(["c_d = 0.02", "c_d = 0.01 (paper)", "c_d = 0.005", "c_d = 0.0025", "0.5% (paper)"],
                fontsize=8)
for a in ax.flat:
    a.set_xscale("log")
    a.set_xlim(0.02, 3.2)
fig.suptitle(f"Cold collapse onto a black hole at t = {main['t']:.0f} t_i (Thoul & Weinberg Fig 5): "
             f"collapsed mass {main['collapsed']:.1f} x top hat")
fig.tight_layout()
figure = os.path.join(args.out, "dark_blackhole.png")
fig.savefig(figure, dpi=100)
ov.finish(c, figure)
