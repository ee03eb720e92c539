"""The background models of [cosmology] model (eds, lcdm, open) against independent answers.

`onion cosmology` prints each model's age t(z), H(z), growth factor D(z) (D(0) = 1), growth
rate f = dln D / dln a, Omega_m(z) and Delta_vir at 200 redshifts from 0 to 1000. Here:
- t and H against astropy.cosmology (FlatLambdaCDM and LambdaCDM with Tcmb0 = 0: no radiation,
  as onion's models have none), whose flat and Einstein-de Sitter ages are closed forms; the
  open model's age against its closed form, H0 t = sqrt(1 + Omega z) / ((1 - Omega)(1 + z)) -
  Omega / (2 (1 - Omega)^(3/2)) arccosh(1 + 2 (1 - Omega) / (Omega (1 + z))) (Peebles 1993,
  Principles of Physical Cosmology, §13), as astropy integrates that one by scipy's quad and
  is off by up to 2e-6 at z > 10. onion integrates t(a) by Gauss-Legendre quadrature in
  sqrt(a) and inverts it by Newton's method. Tolerance 1e-9 relative: the quadrature's error
  (16 nodes on panels at most 0.5 wide in sqrt(a); halving the panels changes nothing above
  1e-15) and the Newton inversion's (to 1e-14 in ln a) are far below it; it is set at the
  accuracy a run's redshifts need and a differently organised integral still meets.
- D and f against a separate integration of the growth equation
  D'' + (2 + dln H / dln a) D' = (3/2) Omega_m(a) D (primes: d / dln a), from the growing mode
  D = a, f = 1 deep in matter domination (a = 1e-5, where the decaying mode and the curvature
  and Lambda corrections are below 1e-9), by scipy's DOP853 at rtol 1e-12; onion uses Heath's
  integral instead. Tolerance 1e-8 relative: the ODE's own error, measured by halving rtol
  (below 1e-10), and the start's neglect of the O(a) corrections set it.
- Delta_vir against Bryan & Norman (1998) eq (6) evaluated from astropy's Omega_m(z); and in
  Einstein-de Sitter every column against its closed form (t = t0 (1+z)^-3/2, D = a, f = 1,
  Delta_vir = 18 pi^2) to 1e-12.
"""
import io
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402

from astropy import units as u  # noqa: E402
from astropy.cosmology import FlatLambdaCDM, LambdaCDM  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

args = ov.arguments(__doc__)
os.makedirs(args.out, exist_ok=True)

MODELS = {
    "eds": dict(h0=50.0, om=1.0, ol=0.0),
    "lcdm": dict(h0=67.66, om=0.3111, ol=1.0 - 0.3111),
    "open": dict(h0=70.0, om=0.3, ol=0.0),
}


def table(model):
    text = subprocess.run([args.onion, "cosmology", "--set", f"cosmology.model={model}",
                           "--z-max", "1000", "--points", "200"],
                          check=True, capture_output=True, text=True).stdout
    rows = "\n".join(line for line in text.splitlines() if not line.startswith("#"))
    return np.genfromtxt(io.StringIO(rows), delimiter=",", names=True)


def growth_by_ode(om, ol, a):
    ok = 1.0 - om - ol

    def e2(x):
        return om * np.exp(-3 * x) + ok * np.exp(-2 * x) + ol

    def rhs(x, y):
        d, dp = y
        dln_h = -(1.5 * om * np.exp(-3 * x) + ok * np.exp(-2 * x)) / e2(x)
        return [dp, -(2.0 + dln_h) * dp + 1.5 * om * np.exp(-3 * x) / e2(x) * d]

    x0 = np.log(1e-5)
    xs = np.log(a)
    order = np.argsort(xs)
    sol = solve_ivp(rhs, (x0, 0.0), [1e-5, 1e-5], method="DOP853", rtol=1e-12, atol=1e-30,
                    t_eval=xs[order])
    assert xs[order][-1] == 0.0  # the table starts at z = 0, where D is normalised
    d = np.empty_like(a)
    f = np.empty_like(a)
    d[order] = sol.y[0] / sol.y[0][-1]
    f[order] = sol.y[1] / sol.y[0]
    return d, f


def bryan_norman(om_z, flat):
    x = om_z - 1.0
    return 18 * np.pi ** 2 + (82 * x - 39 * x ** 2 if flat else 60 * x - 32 * x ** 2)


c = ov.Checks("Background cosmologies: onion cosmology against astropy, an ODE and closed forms")
fig, axes = plt.subplots(2, 3, figsize=(15, 8))
results = {}
for name, p in MODELS.items():
    t = table(name)
    z = t["z"]
    if name == "lcdm":
        ref = FlatLambdaCDM(H0=p["h0"], Om0=p["om"], Tcmb0=0.0)
    else:
        ref = LambdaCDM(H0=p["h0"], Om0=p["om"], Ode0=p["ol"], Tcmb0=0.0)
    age = ref.age(z).to(u.Gyr).value
    if name == "open":  # astropy integrates it by quad, to ~1e-7-1e-6 at z > 10: the closed form
        x = 1.0 - p["om"]
        age = ref.hubble_time.to(u.Gyr).value * (
            np.sqrt(1 + p["om"] * z) / (x * (1 + z))
            - p["om"] / (2 * x ** 1.5) * np.arccosh(1 + 2 * x / (p["om"] * (1 + z))))
    hub = ref.H(z).value
    d_ode, f_ode = growth_by_ode(p["om"], p["ol"], t["a"])
    dvir = bryan_norman(ref.Om(z), flat=p["ol"] > 0 or p["om"] == 1.0)
    err = dict(t=np.max(np.abs(t["t_gyr"] / age - 1)), H=np.max(np.abs(t["H_km_s_Mpc"] / hub - 1)),
               D=np.max(np.abs(t["D"] / d_ode - 1)), f=np.max(np.abs(t["f"] / f_ode - 1)),
               dvir=np.max(np.abs(t["delta_vir"] / dvir - 1)))
    results[name] = (t, age, d_ode, f_ode)
    print(f"{name}: age {t['t_gyr'][0]:.6f} Gyr (astropy {age[0]:.6f}), D(z=1000) = {t['D'][-1]:.6g}, "
          f"f(0) = {t['f'][0]:.6f}, Delta_vir(0) = {t['delta_vir'][0]:.3f}; max rel. differences "
          + ", ".join(f"{k} {v:.2e}" for k, v in err.items()))
    c.less(f"{name}: t(z) against astropy, max relative difference", err["t"], 1e-9)
    c.less(f"{name}: H(z) against astropy", err["H"], 1e-9)
    c.less(f"{name}: D(z) against the growth ODE", err["D"], 1e-8)
    c.less(f"{name}: f(z) against the growth ODE", err["f"], 1e-8)
    c.less(f"{name}: Delta_vir against Bryan & Norman from astropy's Omega_m(z)", err["dvir"], 1e-9)
    if name == "eds":
        t0 = t["t_gyr"][0]
        closed = max(np.max(np.abs(t["t_gyr"] / (t0 * (1 + z) ** -1.5) - 1)),
                     np.max(np.abs(t["D"] / t["a"] - 1)), np.max(np.abs(t["f"] - 1)),
                     np.max(np.abs(t["delta_vir"] / (18 * np.pi ** 2) - 1)))
        c.less("eds: t, D, f and Delta_vir against their closed forms", closed, 1e-12)
    ax = axes[0]
    ax[0].loglog(1 + z, t["t_gyr"], label=f"{name} (onion)")
    ax[0].loglog(1 + z[::10], age[::10], "k.", ms=3)
    ax[1].loglog(1 + z, t["D"], label=name)
    ax[1].loglog(1 + z[::10], d_ode[::10], "k.", ms=3)
    ax[2].semilogx(1 + z, t["f"], label=name)
    ax[2].semilogx(1 + z[::10], f_ode[::10], "k.", ms=3)
    ax = axes[1]
    ax[0].semilogx(1 + z, np.abs(t["t_gyr"] / age - 1) + 1e-17, label=f"{name}: t")
    ax[0].semilogx(1 + z, np.abs(t["H_km_s_Mpc"] / hub - 1) + 1e-17, "--", label=f"{name}: H")
    ax[1].semilogx(1 + z, np.abs(t["D"] / d_ode - 1) + 1e-17, label=f"{name}: D")
    ax[1].semilogx(1 + z, np.abs(t["f"] / f_ode - 1) + 1e-17, "--", label=f"{name}: f")
    ax[2].semilogx(1 + z, t["delta_vir"], label=name)
    ax[2].semilogx(1 + z[::10], dvir[::10], "k.", ms=3)

axes[0][0].set(xlabel="1 + z", ylabel="age t (Gyr)", title="t(z): onion lines, astropy dots")
axes[0][1].set(xlabel="1 + z", ylabel="D (D(0) = 1)", title="growth factor: onion, ODE dots")
axes[0][2].set(xlabel="1 + z", ylabel="f = dln D / dln a", title="growth rate")
for ax in axes[1][:2]:
    ax.set_yscale("log")
    ax.set_ylim(1e-17, 1e-6)
axes[1][0].axhline(1e-9, color="r", lw=0.8)
axes[1][1].axhline(1e-8, color="r", lw=0.8)
axes[1][0].set(xlabel="1 + z", ylabel="|relative difference|",
               title="against astropy (open: its closed form; limit red)")
axes[1][1].set(xlabel="1 + z", ylabel="|relative difference|", title="against the growth ODE")
axes[1][2].set(xlabel="1 + z", ylabel="Delta_vir / rho_crit",
               title="Delta_vir: onion, Bryan & Norman dots")
for row in axes:
    for ax in row:
        ax.legend(fontsize=7)
fig.tight_layout()
path = os.path.join(args.out, "background.png")
fig.savefig(path, dpi=90)
ov.finish(c, path)
