"""§4.1, Fig 6: the mean profile of a 2-sigma peak, as onion lays it out in shells.

The reference is computed here from the paper's formulas alone: eq (36) with psi of eq (37)
for n = -2 in its closed form psi = sqrt(pi) erf(s/2) / s (s = r/R_f), the curvature <x> of
eq (38), beta = sqrt((n+3)/(n+5)) = 1/sqrt(3) (the paper prints 1/3: design.md's erratum) and
the Laplacian taken in units of R_* = sqrt(2) R_f (as in BBKS; peak_profile.hpp shows the
paper's check deltabar(2 R_f)/delta_p = 0.6805 decides both readings). Its interior mean
(eq 28) is integrated numerically, independently of onion's closed forms.

onion's side is the initial snapshot of a peak run (N_g = 1000, M_f = 1e12, z_c = 2):
delta(r) = rho/rho_H - 1 in each zone (the zone's mean density, compared with the profile's
mean over the zone) and deltabar(r) = m/((4 pi/3) rho_H r^3) - 1 at each edge, with
rho_H = 1/(6 pi t_i^2).

Checks: deltabar(2 R_f)/delta_p = 0.6805 to the paper's 4 digits; the zone densities against
the profile to 1e-9 (zone means of a smooth profile: limited by the quadrature of the mean);
the interior means at the edges to 1e-9; delta(0)/delta_p -> 1 (a peak of height nu).
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402
from scipy import integrate, special  # noqa: E402

args = ov.arguments(__doc__)
NU, N = 2.0, -2.0
BETA = np.sqrt((N + 3) / (N + 5))
RSTAR_SQ = 6.0 / (N + 5)
KPC = 3.0856775814913673e21


def mean_curvature(beta, nu):  # eq (38), BBKS (6.14)
    num = 3 * (1 - beta**2) + (1.216 - 0.9 * beta**4) * np.exp(-(beta / 2) * (beta * nu / 2) ** 2)
    den = np.sqrt(3 * (1 - beta**2) + 0.45 + (beta * nu / 2) ** 2) + beta * nu / 2
    return beta * nu + num / den


X = mean_curvature(BETA, NU)


def f_over_sigma(s):
    """eq (36) for n = -2: psi = sqrt(pi) erf(s/2)/s, R_f^2 lap psi = -exp(-s^2/4)/2."""
    s = np.asarray(s, dtype=float)
    u = np.maximum(s, 1e-300) / 2
    psi = np.where(s > 1e-8, np.sqrt(np.pi) * special.erf(u) / (2 * u), 1.0 - s**2 / 12)
    lap = RSTAR_SQ * (-0.5 * np.exp(-(s**2) / 4))
    c = 1.0 / (1 - BETA**2)
    return NU * c * (psi + lap / 3) - (X / BETA) * c * (BETA**2 * psi + lap / 3)


F0 = f_over_sigma(0.0)


def mean_f_over_sigma(s):
    return np.array([3 / x**3 * integrate.quad(lambda y: f_over_sigma(y) * y * y, 0, x,
                                               epsabs=0, epsrel=1e-13, limit=200)[0] for x in s])


run = ov.run(args.onion, os.path.join(ov.ROOT, "examples", "peak_adiabatic.toml"), os.path.join(args.out, "peak1000"),
             ["initial.n_shells=1000", "run.max_steps=1"])
r0 = ov.Run(run)
snap = r0.snapshot(0)
t_i = r0.times[0]
import h5py  # noqa: E402
with h5py.File(os.path.join(run, "run.h5"), "r") as f:
    length_cm = ov.code_unit(f["snapshots"][r0.snapshot_names[0]]["gas"]["r"].attrs["units"])
cosmo = r0.summary["cosmology"]
R_F = cosmo["filter_radius_kpc"] * KPC / length_cm
DELTA_P = cosmo["delta_p"]
rho_H = 1 / (6 * np.pi * t_i**2)

r = snap["r"]
s_edges = r / R_F
# Zone means of the profile: (1/V) int delta dV over each zone.
delta_zone_ref = np.array([
    integrate.quad(lambda y: f_over_sigma(y) * y * y, a, b, epsabs=0, epsrel=1e-13)[0]
    * 3 / (b**3 - a**3) for a, b in zip(s_edges[:-1], s_edges[1:])]) / F0 * DELTA_P
delta_zone = snap["rho"] / rho_H - 1
# Interior means at the edges, from the total interior mass (gas + core).
m = snap["m"]
deltabar_edge = m / (4 * np.pi / 3 * rho_H * r**3) - 1
deltabar_ref = mean_f_over_sigma(s_edges) / F0 * DELTA_P

ratio = mean_f_over_sigma([2.0])[0] / F0
c = ov.Checks("Fig 6: mean profile of a 2-sigma peak (n = -2)")
c.within("deltabar(2 R_f)/delta_p (paper 0.6805)", ratio, 0.6805, 0.5e-4 / 0.6805)
c.within("onion's summary filter_ratio against this script's", cosmo["filter_ratio"], ratio, 1e-10)
c.less("max |delta_zone - profile| / delta_p", np.max(np.abs(delta_zone - delta_zone_ref)) / DELTA_P, 1e-9)
c.less("max |deltabar_edge - profile| / delta_p", np.max(np.abs(deltabar_edge - deltabar_ref)) / DELTA_P, 1e-9)
c.within("F(0)/sigma = nu (a peak of height nu)", F0, NU, 1e-12)

s = np.linspace(0, 8, 400)
fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
ax[0].plot(s, f_over_sigma(s), "k-", label=r"$F(r)/\sigma$ (eq 36)")
ax[0].plot(s[1:], mean_f_over_sigma(s[1:]), "k--", label=r"$\overline{F}(r)/\sigma$ (eq 28)")
zc = np.sqrt(s_edges[:-1] * s_edges[1:])
ax[0].plot(zc[::25], (delta_zone / DELTA_P * F0)[::25], "o", ms=3, color="C0", label="onion zones")
ax[0].plot(s_edges[::25], (deltabar_edge / DELTA_P * F0)[::25], "s", ms=3, mfc="none", color="C1",
           label="onion edges (interior mean)")
ax[0].axvline(2.0, color="0.7", lw=0.6)
ax[0].set_xlabel(r"$r/R_f$")
ax[0].set_ylabel(r"$F/\sigma$")
ax[0].set_xlim(0, 8)
ax[0].set_title(f"2σ peak, n = -2: deltabar(2R_f)/delta_p = {ratio:.4f}")
ax[0].legend(fontsize=8)
ax[1].semilogy(zc, np.maximum(np.abs(delta_zone - delta_zone_ref) / DELTA_P, 1e-18), lw=0.8, label="zones")
ax[1].semilogy(s_edges[1:], np.maximum(np.abs(deltabar_edge - deltabar_ref)[1:] / DELTA_P, 1e-18), lw=0.8,
               label="edges")
ax[1].set_xlabel(r"$r/R_f$")
ax[1].set_ylabel(r"|onion - eq 36| / $\delta_p$")
ax[1].legend(fontsize=8)
fig.tight_layout()
path = os.path.join(args.out, "fig6.png")
fig.savefig(path, dpi=110)
ov.finish(c, path)
