"""§3.2, Figs 3-4: Bertschinger's (1985) self-similar shocked accretion of a gamma = 5/3 gas.

The run: examples/bertschinger.toml, the paper's Gaussian seed (eq 23, delta_i(0) = 0.2, R_i = 1, Hubble
flow at t_i = 1, cold), N_g = 1000, to tau = t/t_i = 5000. The reference: onion's own
similarity solution (`onion similarity`, analysis/similarity.hpp: the similarity ODEs shot for
the shock radius, lambda_s = 0.338976 for gamma = 5/3, Bertschinger's 0.339). Profiles in the
units of eqs (30)-(34), lambda = r/r_ta with r_ta the radius where v changes sign (the shell
turning around now), at tau = 1000 ... 5000 as in Fig 4; a shell's trajectory scaled to its
own turnaround radius and time as in Fig 3.

What the errors are: the profiles approach the solution as the seed's mass becomes a smaller
part of the collapsed mass (as tau^(-2/3)): the rms error of ln M over 0.1 <= lambda <= 1
(away from the shock, |lambda/lambda_s - 1| > 0.1) falls from 4.0% at tau = 1000 to 1.2% at
5000 and is then nearly the same at N_g = 500, 1000 and 2000 (1.23%, 1.17%, 1.13%). Not the
seed's memory, as this text once said, but eq (14)'s first-order time error (the steps, set by
eq 19 at the centre, do not shrink with N_g): the compatible update at N_g = 1000 has 0.53%.
The pressure inside the shock is the part that resolution limits (2.2%, 1.6%, 1.2% at N_g =
500, 1000, 2000, tau = 5000; compatible, N_g = 1000: 0.8%). So:

Checks (N_g = 1000 unless stated):
- the errors of D and M at tau = 5000 are less than half those at tau = 1000 (the approach
  of Fig 4; V, small from the start, falls from 0.0073 to 0.0034 by tau = 2000 and then
  creeps up to 0.0043 with the pressure error, which resolution limits);
- the pressure error at tau = 5000 falls with resolution, N_g = 500 -> 1000 -> 2000;
- at tau = 5000: rms ln M < 2%, rms ln D < 3%, rms ln P < 3%, rms V < 0.01, bounds 1.5 times
  the N-independent residual above (M 1.13%, D 1.8%, V 0.004 at N_g = 2000; P at N_g = 1000);
- the shock (the outermost zone with P above half the post-shock P of the solution) within two
  zone widths of lambda_s at tau = 3000, 4000, 5000 (the shock of eq 15 with c_q = 4 is 4-5
  zones wide);
- Fig 3: shells that turn around at tau = 400-800, well outside the seed, follow the
  similarity trajectory r/r'_ta (t/t_ta) to within 3% of r'_ta from t = 0.3 t_ta to the end of
  the run (the snapshot cadence, 20 t_i, limits how well r'_ta and t_ta are found: a parabola
  through the three snapshots around the maximum);
- the total energy is conserved to better than 0.2% (the paper's figure).
The same run at N_g = 1000 with [scheme] energy_update = "compatible" (issue 19): its rms
errors at tau = 5000 no larger than eq (14)'s, and its energy error reported and checked
against the same 0.2%.
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402

args = ov.arguments(__doc__)
toml = os.path.join(ov.ROOT, "examples", "bertschinger.toml")

# The similarity solution and one shell's trajectory, from onion itself.
sim_csv, traj_csv = os.path.join(args.out, "similarity.csv"), os.path.join(args.out, "trajectory.csv")
log = subprocess.run([args.onion, "similarity", "--out", sim_csv, "--trajectory", traj_csv],
                     check=True, capture_output=True, text=True).stderr
LAMBDA_S = float(log.split("lambda_s =")[1])
sim = np.genfromtxt(sim_csv, delimiter=",", names=True)
traj = np.genfromtxt(traj_csv, delimiter=",", names=True)
i_shock = int(np.where(sim["lambda"] == LAMBDA_S)[0][0])  # post-shock row; the pre-shock follows
P_POST = sim["P"][i_shock]


def similarity(lam, column):
    """The solution at lam, interpolated in ln lambda on its own side of the shock."""
    L, y = sim["lambda"], sim[column]
    inner = np.interp(np.log(lam), np.log(L[:i_shock + 1]), y[:i_shock + 1])
    outer = np.interp(np.log(lam), np.log(L[i_shock + 1:]), y[i_shock + 1:])
    return np.where(lam <= LAMBDA_S, inner, outer)


def turnaround_radius(r, v):
    i = np.where((v[:-1] < 0) & (v[1:] >= 0))[0][-1]
    return r[i] - v[i] * (r[i + 1] - r[i]) / (v[i + 1] - v[i])


def profiles(snap, t):
    r_ta = turnaround_radius(snap["r"], snap["v"])
    rho_H = 1.0 / (6.0 * np.pi * t * t)
    lam = snap["r"] / r_ta
    p = dict(t=t, r_ta=r_ta, lam=lam, lam_z=np.sqrt(lam[1:] * lam[:-1]), V=snap["v"] * t / r_ta,
             D=snap["rho"] / rho_H, P=snap["p"] * t * t / r_ta**2 / rho_H,
             M=snap["m"] / (4 * np.pi / 3 * rho_H * r_ta**3))
    shocked = np.where(p["P"] > 0.5 * P_POST)[0].max()
    p["lam_shock"] = p["lam_z"][shocked]
    p["zone_width"] = lam[shocked + 1] - lam[shocked]
    away = lambda L: (L > 0.1) & (L < 1.0) & (np.abs(L / LAMBDA_S - 1) > 0.1)  # noqa: E731
    e, z = away(p["lam"]), away(p["lam_z"])
    inner = z & (p["lam_z"] < LAMBDA_S)  # the cold infall has P = 0
    p["err"] = dict(
        V=np.sqrt(np.mean((p["V"][e] - similarity(p["lam"][e], "V")) ** 2)),
        M=np.sqrt(np.mean(np.log(p["M"][e] / similarity(p["lam"][e], "M")) ** 2)),
        D=np.sqrt(np.mean(np.log(p["D"][z] / similarity(p["lam_z"][z], "D")) ** 2)),
        P=np.sqrt(np.mean(np.log(p["P"][inner] / similarity(p["lam_z"][inner], "P")) ** 2)))
    return p


def run_profiles(n, every, update="paper"):
    folder = ov.run(args.onion, toml, os.path.join(args.out, f"{update}_n{n}"),
                    [f"initial.n_shells={n}", f"output.snapshot_every={every}",
                     f"scheme.energy_update={update}"])
    run = ov.Run(folder)
    keep = [k for k, t in enumerate(run.times) if t > 999 and abs(t / 1000 - round(t / 1000)) < 0.01]
    return run, [profiles(run.snapshot(k), run.times[k]) for k in keep]


run, fig4 = run_profiles(1000, 20)
studies = {n: run_profiles(n, 1000)[1] for n in (500, 2000)}
studies[1000] = fig4
compatible_run, compatible = run_profiles(1000, 1000, "compatible")
for n in (500, 1000, 2000):
    for p in studies[n]:
        e = p["err"]
        print(f"N_g = {n:4d}, tau = {p['t']:6.0f}: r_ta = {p['r_ta']:7.2f}, shock at {p['lam_shock']:.4f} "
              f"({p['lam_shock'] / LAMBDA_S - 1:+.3f}); rms errors V {e['V']:.4f}, ln D {e['D']:.4f}, "
              f"ln P {e['P']:.4f}, ln M {e['M']:.4f}")

c = ov.Checks("Figs 3-4: Bertschinger's self-similar collapse, gamma = 5/3")
first, last = fig4[0], fig4[-1]
for q in ("D", "M"):
    c.less(f"rms error of {q} at tau = 5000 over tau = 1000", last["err"][q] / first["err"][q], 0.5)
p_err = [studies[n][-1]["err"]["P"] for n in (500, 1000, 2000)]
c.true("pressure error at tau = 5000 falls with N_g = 500, 1000, 2000", p_err[0] > p_err[1] > p_err[2],
       ", ".join(f"{x:.4f}" for x in p_err))
for q, limit in (("M", 0.02), ("D", 0.03), ("P", 0.03), ("V", 0.01)):
    c.less(f"rms error of {'ln ' if q != 'V' else ''}{q} at tau = 5000", last["err"][q], limit)
for p in fig4[2:]:
    c.less(f"|lambda_shock - lambda_s| / zone width at tau = {p['t']:.0f}",
           abs(p["lam_shock"] - LAMBDA_S) / p["zone_width"], 2.0)

# Fig 3: every edge that turns around at tau = 400-800, scaled to its own turnaround.
r_all, t_all = run.field_over_time("r"), run.times
worst, shells = 0.0, []
for i in range(1, r_all.shape[1]):
    k = int(np.argmax(r_all[:, i]))
    if k == 0 or k == len(t_all) - 1 or not (400 < t_all[k] < 800):
        continue
    # The maximum of the parabola through the three snapshots around it.
    tt, rr = t_all[k - 1:k + 2], r_all[k - 1:k + 2, i]
    a, b, c0 = np.polyfit(tt - tt[1], rr, 2)
    t_ta = tt[1] - b / (2 * a)
    r_ta = c0 - b * b / (4 * a)
    x, y = t_all / t_ta, r_all[:, i] / r_ta
    sel = x >= 0.3
    dev = np.max(np.abs(y[sel] - np.interp(x[sel], traj["t_over_tta"], traj["r_over_rta"])))
    worst = max(worst, dev)
    shells.append((i, x, y))
c.true("shells turning around at tau = 400-800", len(shells) > 10, f"{len(shells)} shells")
c.less("Fig 3: max |r/r'_ta - similarity| from t = 0.3 t_ta on", worst, 0.03)
c.less("energy error (paper: 0.2%)", run.summary["energy_error"], 2e-3)
for p in compatible:
    e = p["err"]
    print(f"compatible, N_g = 1000, tau = {p['t']:6.0f}: shock at {p['lam_shock']:.4f} "
          f"({p['lam_shock'] / LAMBDA_S - 1:+.3f}); rms errors V {e['V']:.4f}, ln D {e['D']:.4f}, "
          f"ln P {e['P']:.4f}, ln M {e['M']:.4f}")
print(f"energy error: paper {run.summary['energy_error']:.3e}, "
      f"compatible {compatible_run.summary['energy_error']:.3e}")
for q in "VDPM":
    c.less(f"compatible: rms error of {q} at tau = 5000 over the paper update's",
           compatible[-1]["err"][q] / last["err"][q], 1.0)
c.less("compatible: energy error (paper: 0.2%)", compatible_run.summary["energy_error"], 2e-3)

fig, ax = plt.subplots(2, 3, figsize=(15, 8.5))
ax = ax.ravel()
grid = np.logspace(-2, 0, 800)  # the solution ends at the turnaround radius
for p in fig4:
    color = plt.cm.viridis((p["t"] - 1000) / 4500)
    lbl = rf"$\tau$ = {p['t']:.0f}"
    ax[0].plot(p["lam"], p["V"], color=color, lw=1, label=lbl)
    ax[1].loglog(p["lam_z"], p["D"], color=color, lw=1)
    ax[2].loglog(p["lam_z"], np.where(p["P"] > 0, p["P"], np.nan), color=color, lw=1)
    ax[3].loglog(p["lam"], p["M"], color=color, lw=1)
for a, q in zip(ax[:4], "VDPM"):
    a.plot(grid, similarity(grid, q), "k--", lw=1, label="similarity solution")
    a.set_xlim(0.01, 2)
    a.set_xlabel(r"$\lambda = r/r_{ta}$")
    a.set_ylabel(q)
    a.axvline(LAMBDA_S, color="0.8", lw=0.5)
ax[0].set_xscale("log")
ax[2].set_ylim(1e-2, 1e6)
ax[0].legend(fontsize=7)
ax[0].set_title("Fig 4: V, D, P, M")
for i, x, y in shells[:: max(1, len(shells) // 5)]:
    ax[4].plot(x, y, lw=0.8)
ax[4].plot(traj["t_over_tta"], traj["r_over_rta"], "k--", lw=1, label="similarity")
ax[4].set_xlabel(r"$t/t_{ta}$")
ax[4].set_ylabel(r"$r/r'_{ta}$")
ax[4].set_xlim(0, 12)
ax[4].set_title(f"Fig 3: {len(shells)} shells turning around at tau = 400-800 (5 shown)")
ax[4].legend(fontsize=8)
for q, m in zip("VDPM", "osd^"):
    ax[5].semilogy([p["t"] for p in fig4], [p["err"][q] for p in fig4], m + "-", label=q if q == "V" else f"ln {q}")
for q, m in zip("VDPM", "osd^"):
    ax[5].semilogy([p["t"] for p in compatible], [p["err"][q] for p in compatible], m + "--", mfc="none",
                   color=ax[5].get_lines()["VDPM".index(q)].get_color(), label=f"{q}, compatible")
ax[5].set_xlabel(r"$\tau$")
ax[5].set_ylabel(r"rms error, $0.1 < \lambda < 1$ off the shock")
ax[5].legend(fontsize=7, ncol=2)
fig.suptitle(f"Bertschinger (1985), gamma = 5/3, N_g = 1000: lambda_s = {LAMBDA_S:.6f}")
fig.tight_layout()
path = os.path.join(args.out, "bertschinger.png")
fig.savefig(path, dpi=100)
ov.finish(c, path)
