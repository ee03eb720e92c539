"""§5, the pre-heating test: a pure-fluid M_f = 1e15 M_sun collapse (z_c = 2, N_g = 1000, the
paper's scheme: explicit with the cooling timestep and freezing) with the gas held at a
temperature T_pre until it shocks (`[gas] preheat_temperature`).

The paper: "The pre-heating has little or no effect on the mass of gas that cools until the
pre-heat temperature reaches 10^7.9 K, about 25% of the perturbation's virial temperature.
At higher temperatures, pressure support prevents gas shells from turning around and
collapsing." Checked:
1. the threshold: the shells still collapse and shock (M_s at least half its value without
   pre-heating) at 10^7.5 K and no longer do at 10^7.9 K, so the threshold lies in
   (10^7.5, 10^7.9] K. The grid is 0, 10^7, 10^7.5, 10^7.9, 10^8.3 K: at 10^7.6 K the run
   grinds (13 million steps reach only 0.70 t0, the Courant step at ~1.6e-8 t0 in zone 10):
   gas that is nearly pressure supported falls onto the wall without ever shocking, so it is
   held at T_pre and collapses isothermally into a thin dense layer;
2. below the threshold by 0.3 dex or more, the cooled mass M_c within a factor 1.5 of its
   value without pre-heating ("little or no effect": the paper gives no number; §2.4 allows
   ~10% from the freezing alone, and a pre-heated shell shocks later and weaker, so onion
   only checks that M_c is of the same size);
3. above it, M_c below 10% of its value without pre-heating (the collapse is prevented).
The virial temperature the paper relates the threshold to is printed (White & Frenk's T_vir
of a halo of mass M_s at z = 0, `onion white-frenk`), not checked: "virial temperature" is
not defined more closely in the paper.
Label `long`: 5 collapses, about 3 minutes on one core.
"""
import csv
import io
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402

args = ov.arguments(__doc__)
collapse = os.path.join(ov.ROOT, "examples", "collapse.toml")
LOG_T = [None, 7.0, 7.5, 7.9, 8.3]
rows = []
for log_t in LOG_T:
    t_pre = 0.0 if log_t is None else 10**log_t
    name = "none" if log_t is None else f"T{log_t:.1f}"
    folder = ov.run(args.onion, collapse, os.path.join(args.out, name),
                    ["peak.filter_mass=1e15", "energy.integrator=explicit", "energy.freezing=auto",
                     f"gas.preheat_temperature={t_pre}", "output.snapshot_every=0.25", "output.history_every=1000"])
    s = ov.Run(folder).summary
    m = s["shell_masses"]
    rows.append((log_t, m["shocked"], m["cooled"], s["energy_error"]))
    print(f"T_pre = {'0' if log_t is None else f'10^{log_t:.1f}'} K: M_s = {m['shocked']:.4g} M_f, "
          f"M_c = {m['cooled']:.4g} M_f, energy error {s['energy_error']:.2g}")
_, ms0, mc0, _ = rows[0]
heated = rows[1:]
collapsed = [r for r in heated if r[1] >= 0.5 * ms0]
prevented = [r for r in heated if r[1] < 0.5 * ms0]
threshold = min(r[0] for r in prevented) if prevented else np.inf
last_collapse = max((r[0] for r in collapsed), default=-np.inf)
wf = subprocess.run([args.onion, "white-frenk", "--from", f"{np.log10(ms0 * 1e15):.6f}", "--to",
                     f"{np.log10(ms0 * 1e15):.6f}", "--step", "1"], check=True, capture_output=True, text=True).stdout
t_vir = float(next(csv.DictReader(io.StringIO("\n".join(line for line in wf.splitlines()
                                                        if not line.startswith("#")))))["T_vir_K"])
print(f"threshold 10^{threshold:.1f} K = {10**threshold / t_vir:.2f} of T_vir = {t_vir:.3g} K "
      f"(White & Frenk, M = M_s = {ms0 * 1e15:.3g} M_sun); paper: 10^7.9 K, about 25%")

c = ov.Checks("§5 pre-heating, M_f = 1e15 pure fluid")
c.true("1. collapse at 10^7.5 K, prevented at 10^7.9 K (M_s above / below half its unheated value)",
       abs(last_collapse - 7.5) < 1e-9 and abs(threshold - 7.9) < 1e-9,
       f"last collapse at 10^{last_collapse:.1f}, first prevented at 10^{threshold:.1f}")
below = [r for r in heated if r[0] <= threshold - 0.3 + 1e-9]
c.true("2. M_c within x1.5 of the unheated run for T_pre <= threshold - 0.3 dex", below and all(
    mc0 / 1.5 <= r[2] <= 1.5 * mc0 for r in below), " ".join(f"10^{r[0]:.1f}: {r[2] / mc0:.3f}" for r in below))
above = [r for r in heated if r[0] >= threshold]
c.true("3. M_c below 10% of the unheated run from the threshold up", above and all(r[2] < 0.1 * mc0 for r in above),
       " ".join(f"10^{r[0]:.1f}: {r[2] / mc0:.3f}" for r in above))

fig, ax = plt.subplots(figsize=(6.5, 4.5))
x = [r[0] for r in heated]
ax.plot(x, [r[1] / ms0 for r in heated], "o-", label="M$_s$ / M$_s$(no pre-heating)")
ax.plot(x, [r[2] / mc0 for r in heated], "s-", label="M$_c$ / M$_c$(no pre-heating)")
ax.axvline(7.9, color="grey", ls=":", label="paper: threshold 10$^{7.9}$ K")
ax.set(xlabel="log$_{10}$ T$_{pre}$ (K)", ylabel="ratio to the unheated run", ylim=(-0.05, 1.6),
       title="§5 pre-heating: M$_f$ = 10$^{15}$ M$_\\odot$, pure fluid, z$_c$ = 2")
ax.legend()
path = os.path.join(args.out, "preheat.png")
fig.savefig(path, dpi=120, bbox_inches="tight")
ov.finish(c, path)
