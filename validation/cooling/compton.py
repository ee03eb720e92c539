"""§2.2: Compton cooling off the cosmic microwave background against its closed form.

Lambda_C = 4 sigma_T a T_CMB^4 k_B (T - T_CMB) n_e / (m_e c), T_CMB = 2.726 K (1 + z)
(Weymann 1965), evaluated here with CODATA 2018 constants independently of onion: the
`compton` column of `onion cooling-curve` (with [cooling] compton = true) must agree to 1e-8
(the CSV carries 11 digits of each factor) at z = 0, 3 and 10 up to 1e9 K from where there are
electrons to speak of (n_e / n_H > 1e-100, ~1600 K, without a background); it heats
below T_CMB; with T_CMB(z = 0) = 2.7 K and
T >> T_CMB it is KWH's (Table 2) 5.41e-36 n_e T (1 + z)^4 erg cm^-3 s^-1 to 0.1% (their
three digits); and it matters, as §2.2 says, at z >~ 10 but not at the paper's z <~ 2: for
ionized gas the Compton cooling time t_C = (3/2) n k T / Lambda_C (independent of T and
density) is shorter than the Einstein-de Sitter Hubble time 2 / (3 H(z)) (H_0 = 50 km/s/Mpc)
at z = 10 and more than ten times longer at z = 2.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cooling_common as cc  # noqa: E402
from cooling_common import np, ov, K_B, M_E, C_LIGHT, SIGMA_T, A_RAD  # noqa: E402
from onion_validation import plt  # noqa: E402

args = ov.arguments(__doc__)
checks = ov.Checks("Compton cooling off the CMB (§2.2)")
curves = {}
for z in (0.0, 3.0, 10.0):
    nH = 1e-4
    c = cc.cooling_curve(args.onion, os.path.join(args.out, f"compton_z{z:g}.csv"), nH=nH, z=z,
                         t_min=10.0, t_max=1e9, per_dex=50, sets=["cooling.compton=true"])
    T = c["T"]
    t_cmb = 2.726 * (1 + z)
    closed = 4 * SIGMA_T * A_RAD * t_cmb**4 * K_B * (T - t_cmb) * c["x_e"] * nH / (M_E * C_LIGHT) / nH**2
    # away from T_CMB, where T - T_CMB loses the CSV's digits, and where there are electrons
    ok = (np.abs(T - t_cmb) > 1e-3 * T) & (c["x_e"] > 1e-100) & (closed != 0)
    err = np.max(np.abs(c["compton"][ok] / closed[ok] - 1))
    checks.less(f"z = {z:g}: max |Lambda_C / closed form - 1|, {T[ok].min():.0f} K - 1e9 K", err, 1e-8)
    curves[z] = c
    print(f"  z = {z:g}: Compton coefficient per electron per K: "
          f"{4 * SIGMA_T * A_RAD * t_cmb**4 * K_B / (M_E * C_LIGHT):.5g} erg s^-1 K^-1")

# Heating below T_CMB: at z = 10 (T_CMB = 30 K), gas at 10-20 K (photoionized, so that it has
# electrons: a power-law background).
c = cc.cooling_curve(args.onion, os.path.join(args.out, "compton_cold.csv"), nH=1e-4, z=3.0,
                     t_min=2.0, t_max=20.0, per_dex=20,
                     sets=["cooling.compton=true", "cooling.uvb=powerlaw", "cooling.z_reion=6"])
checks.true("Compton heats below T_CMB (z = 3, T < 10.9 K)", np.all(c["compton"][c["T"] < 10.9] < 0),
            f"at 2 K: {c['compton'][0]:.3g} erg cm^3 s^-1")
checks.true("and cools above it", np.all(c["compton"][c["T"] > 11.0] > 0))

# KWH Table 2: 5.41e-36 n_e T (1 + z)^4, with T_CMB(0) = 2.7 K.
c = cc.cooling_curve(args.onion, os.path.join(args.out, "compton_kwh.csv"), nH=1.0, z=2.0,
                     t_min=1e7, t_max=1e8, per_dex=1, sets=["cooling.compton=true", "cooling.t_cmb=2.7"])
kwh = c["compton"][0] * 1.0 / (c["x_e"][0] * c["T"][0] * 3.0**4)
checks.within("Lambda_C / (n_e T (1+z)^4) with T_CMB = 2.7 K vs KWH's 5.41e-36", kwh, 5.41e-36, 1e-3)

# When it matters (§2.2): t_C against the Hubble time, for ionized gas at 1e6 K.
H0 = 50e5 / 3.0856775814913673e24  # s^-1
for z, below in ((10.0, True), (2.0, False)):
    c = cc.cooling_curve(args.onion, os.path.join(args.out, f"compton_tc_z{z:g}.csv"), nH=1e-3,
                         z=z, t_min=1e6, t_max=1e7, per_dex=1, sets=["cooling.compton=true"])
    rho = 1e-3 * 1.67262192369e-24 / 0.76
    n_tot = rho / (c["mu"][0] * 1.67262192369e-24)
    t_c = 1.5 * n_tot * K_B * c["T"][0] / (c["compton"][0] * 1e-6)  # compton column is per n_H^2
    t_h = 2.0 / (3.0 * H0 * (1 + z) ** 1.5)
    print(f"  z = {z:g}: t_C = {t_c:.4g} s, Hubble time {t_h:.4g} s, ratio {t_c / t_h:.3g}")
    if below:
        checks.less(f"z = {z:g}: t_C / t_Hubble", t_c / t_h, 1.0)
    else:
        checks.true(f"z = {z:g}: t_C / t_Hubble > 10", t_c / t_h > 10.0, f"{t_c / t_h:.3g}")

fig, ax = plt.subplots(figsize=(7, 5))
for z, color in zip(curves, ["C0", "C1", "C2"]):
    c = curves[z]
    ax.loglog(c["T"], np.abs(c["compton"]), "-", color=color, label=f"|Compton| / $n_H^2$, z = {z:g}")
    ax.loglog(c["T"], c["cooling"] - c["compton"], ":", color=color, lw=1)
ax.loglog([], [], "k:", label="two-body cooling (same z)")
ax.set_xlabel("T [K]")
ax.set_ylabel("rate / $n_H^2$ [erg cm$^3$ s$^{-1}$], $n_H$ = 1e-4 cm$^{-3}$")
ax.set_ylim(1e-30, 1e-18)
ax.set_title("Compton cooling in collisional equilibrium (T_CMB = 2.726 (1+z) K)")
ax.legend(fontsize=8)
fig.tight_layout()
figure = os.path.join(args.out, "cooling_compton.png")
fig.savefig(figure, dpi=100)
ov.finish(checks, figure)
