"""§4.2 and §5, Figs 11-12: which gas cools by z = 0, pure-fluid and mixed collapses over mass.

Two `onion sweep`s of examples/collapse.toml (peak profile, z_c = 2, no UV background) for
M_f = 1e7 ... 1e17 solar masses in steps of 0.25 dex, with the paper's scheme (explicit energy
update with the cooling timestep and freezing, c_f = 1e-2): pure_fluid.toml (Omega_b = 1,
N_g = 1000) and mixed.toml (Omega_b = 0.1, N_g = 500, N_d = 10,000). As in the paper, the
perturbation is simulated out to 8 M_f ([peak] mass = 8): that is what its wall at
r_c = 0.4 R_f for N_g = 1000 implies (0.99 of the innermost shell's radius; onion's gives
0.389 R_f), every shell has shocked by z = 0, and M_s is the whole simulated gas mass. With
onion's default of 32 M_f (outer shells still falling in at z = 0) the shock has reached only
19-20 M_f by z = 0: the same runs, read against that M_s, sit 0.35-0.4 dex further right (the
low-mass transition at M_s = 10^8.9, docs/cooled-mass.md). Every series here has onion's
[boundary] cushion = 1: cooled sheets resting on the hot zone at the wall sink through it
instead of holding the run to their Courant step for millions of steps (docs/physics.md, "Cooling
collapses": it changes M_c/M_s by at most 0.007 except in the regime where the paper finds M_c
sensitive to the central boundary, 10^9.5-10^11.5, by up to 0.08). From results.csv: the
shocked gas mass M_s and the cooled gas mass M_c at z = 0 (and M_c within one post-shock
dynamical time, §5). Fig 12 adds the White & Frenk (1991) estimate for the pure fluid
(`onion white-frenk`: a singular isothermal sphere of total mass M_s at the virial
temperature, overdensity 178, cooling within the age of the universe at z = 0).

The paper's findings, checked point by point (docs/cooled-mass.md, "Figs 11-12"):
1. Pure fluid: "For M_s below 10^8.5 ... M_c = 0", then "virtually all of the shocked gas
   cools": the transition, where M_c/M_s first reaches 0.5 (interpolated in log M_s between
   the runs on either side), within 0.25 dex of 10^8.5 (the paper's runs are 0.25 dex apart,
   and so are onion's), and M_c/M_s < 0.05 below 10^8.3.
2. Pure fluid, from 0.25 dex above the transition to 10^11: M_c/M_s > 0.8.
3. Above 10^11 M_c/M_s falls, but much less rapidly than M_s^-1, so M_c increases with M_s
   (both series; allowing 10% dips, the freezing noise of §2.4).
4. "the transition from the intermediate-mass regime to the high-mass regime [M_s ~ 10^11]
   is not a sharp one. Five orders of magnitude above the transition mass, the fraction of
   shocked gas that is able to cool is still ~20% in the pure fluid case and ~5% in the
   mixed" (§5): M_c/M_s (interpolated) at M_s/Omega_b = 10^16 within a factor 2 of 0.2 and
   of 0.05 (a "~" read off a log figure).
5. "As expected, the transition at high masses occurs at a lower threshold than in the case
   of a pure fluid collapse" (§4.3; t_cool/t_dyn is larger by Omega/Omega_b): the high-mass
   transition, where M_c/M_s first falls below 0.5 again above the low-mass one (interpolated),
   lower in log(M_s/Omega_b) for the mixed series than for the pure fluid. (Read first as the
   low-mass transition; the paper says nothing of that one for the mixed series.)
6. "The agreement between our numerical results and the White & Frenk analysis" (§5) at high
   mass: the pure fluid's M_c within a factor 2 of White & Frenk's for M_s > 10^12 (both
   are estimates of the same order; the paper shows them close on a log-log plot).
7. "The same series of calculations for z_c = 1 ... the trend of M_c/M_s versus M_s is very
   similar" (pure_fluid_zc1.toml, 0.25 dex apart): its transition within 0.25 dex (one step of
   the z_c = 2 grid) of the z_c = 2 one, and M_c/M_s within 0.15 of the z_c = 2 series
   (interpolated at the same M_s) over the z_c = 1 runs above its transition.
7b. Onion's own check behind 7: without cooling "the results of a collapse are the same for all
   values of M_f and z_c" in scaled units (§4.2: r ~ M_f^(1/3) (1 + z_c)^-1, t ~ (1 + z_c)^-3/2),
   and at the low-mass transition gas cools as soon as it is heated above 1e4 K. So z_c = 1 at
   t0 (2.828 t_c; zc1_scaled_mass.toml) and z_c = 2 at the same 2.828 t_c = 0.544 t0 and
   (2/3)^(3/2) the filter mass (zc2_scaled_time.toml) must have the same transition in scaled
   M_f, within one step (0.125 dex) of those grids. The rest of 7's transition shift is the
   extra scaled time to z = 0 that z_c = 2 has (5.2 t_c).
8. "Runs with N_g = 5000 and r_c = 0.2 R_f yield essentially identical results" (§4.2;
   pure_fluid_ng5000.toml, 1 dex apart): M_c within 10% of the N_g = 1000 series' at the same
   M_f wherever the latter is above 0.1 M_f, 10% being the run-to-run variation with the
   number of shells that §2.4 reports in one regime.
8b. Onion's own check behind 8: the same pair with [energy] freeze_lapse = true
   (pure_fluid_lapse_1dex.toml, pure_fluid_ng5000_lapse.toml), the same bound. design.md's sticky
   flag freezes gas that met t_cool < c_f t_dyn in its infall even after its shock heated it to
   1e8 K, and how much of it reaches the wall hot depends on the number of shells; with the
   flag lapsing while such gas is hot and slow to cool, M_c should not. The third panel shows
   M_c / M_f of all four series against M_f.
Robustness (onion's own addition, §4.2 item 5 of the issue): the pure-fluid series again with
ARKODE IMEX, no freezing and the wall absorbing cold gas settled on it (pure_fluid_stiff.toml):
findings 1-3 must hold for it too, and M_c is compared with the paper's scheme mass by mass.
White & Frenk's argument is also applied to onion's own adiabatic 8 M_f halo at z = 0 (one more
collapse; printed and drawn, not checked), which separates the halo's structure from what the
collapse dynamics adds (docs/cooled-mass.md). Label `long`: 190 collapses, about 45 minutes on 2 cores (the
runs' own wall times summed: pure 218 s, mixed 275-344 s, z_c = 1 143 s, no freezing 328 s,
N_g = 5000 904 s, the lapse pair 242 s and 3051 s, the scaled pair 21 s). A run
stopped by [run] max_steps (pure_fluid_stiff.toml: 3 million, pure_fluid_ng5000_lapse.toml: 8
million) counts as unfinished. With --freeze-lapse every series that freezes runs with
[energy] freeze_lapse = true instead (docs/cooled-mass.md, "Without freezing").
"""
import csv
import io
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import h5py, np, plt  # noqa: E402

args = ov.arguments(__doc__, lambda p: p.add_argument(
    "--freeze-lapse", action="store_true",
    help="every series that freezes with [energy] freeze_lapse = true (NAME_lapse.toml where there "
         "is one, else a copy of NAME.toml with the key, in OUT/lapse_sweeps); same checks"))
here = os.path.dirname(os.path.abspath(__file__))


def sweep_file(name):
    """The sweep file of series `name` and the folder for its runs (--freeze-lapse: see above)."""
    path = os.path.join(here, name + ".toml")
    with open(path) as f:
        text = f.read()
    if not args.freeze_lapse or '"energy.freezing" = "auto"' not in text or "freeze_lapse" in text:
        return path, os.path.join(args.out, name)
    own = os.path.join(here, name + "_lapse.toml")
    if os.path.exists(own):
        return own, os.path.join(args.out, name + "_lapse")
    copy = os.path.join(args.out, "lapse_sweeps", name + ".toml")
    os.makedirs(os.path.dirname(copy), exist_ok=True)
    text = text.replace('input = "../../examples/collapse.toml"',
                        f'input = "{os.path.join(ov.ROOT, "examples", "collapse.toml")}"')
    with open(copy, "w") as f:
        f.write(text.replace("[sweep.set]\n", '[sweep.set]\n"energy.freeze_lapse" = true\n', 1))
    return copy, os.path.join(args.out, name)


class Series:
    """One sweep's results: total mass M_s/Omega_b, M_s, M_c, M_c within t_dyn (M_sun)."""

    def __init__(self, name, omega_b, z_end=0.0):
        path, out = sweep_file(name)
        subprocess.run([args.onion, "sweep", path, "--out", out, "--quiet"], check=True)
        with open(os.path.join(out, "results.csv")) as f:
            rows = list(csv.DictReader(f))
        # A run stopped by [run] max_steps ends "ok" short of z_end: not finished.
        ok = [r for r in rows if r["status"] == "ok" and abs(float(r["z"]) - z_end) < 1e-3]
        self.finished = (len(ok), len(rows))
        self.name, self.omega_b = name, omega_b
        self.m_f = np.array([float(r["peak.filter_mass"]) for r in ok])
        self.m_s = np.array([float(r["M_s_msun"]) for r in ok])
        self.m_c = np.array([float(r["M_c_msun"]) for r in ok])
        self.m_cd = np.array([float(r["M_c_dyn_msun"]) for r in ok])
        self.steps = np.array([float(r["steps"]) for r in ok])
        self.wall = np.array([float(r["wall_seconds"]) for r in ok])
        self.ratio = self.m_c / self.m_s
        self.log_m = np.log10(self.m_s / omega_b)  # the x axis of Fig 11: log(M_s / Omega_b)
        for mf, s, cm, cd, n, w in zip(self.m_f, self.m_s, self.m_c, self.m_cd, self.steps, self.wall):
            print(f"{name}: M_f = {mf:9.3g}: M_s = {s:9.3g}, M_c = {cm:9.3g} (M_c/M_s = {cm / s:.3f}), "
                  f"within t_dyn {cd:9.3g}; {n:8.0f} steps, {w:6.1f} s")

    def transition(self, against=None):
        """log M (or log of `against`) where M_c/M_s first exceeds 0.5, interpolated between the runs
        either side."""
        x = self.log_m if against is None else np.log10(against)
        above = np.where(self.ratio > 0.5)[0]
        if not len(above) or above[0] == 0:
            return np.inf
        k = above[0]
        return float(np.interp(0.5, [self.ratio[k - 1], self.ratio[k]], [x[k - 1], x[k]]))

    def high_transition(self):
        """log M where M_c/M_s first falls below 0.5 above the low-mass transition, interpolated."""
        start = np.where(self.ratio > 0.5)[0]
        if not len(start):
            return np.inf
        below = [k for k in range(start[0] + 1, len(self.ratio)) if self.ratio[k] < 0.5]
        if not below:
            return np.inf
        k = below[0]
        return float(np.interp(0.5, [self.ratio[k], self.ratio[k - 1]], [self.log_m[k], self.log_m[k - 1]]))

    def m_c_at(self, m_f):
        """M_c of the run at filter mass m_f."""
        return self.m_c[self.m_f == m_f][0]

    def ratio_at(self, log_m):
        return float(np.interp(log_m, self.log_m, self.ratio))


pure = Series("pure_fluid", 1.0)
mixed = Series("mixed", 0.1)
stiff = Series("pure_fluid_stiff", 1.0)
zc1 = Series("pure_fluid_zc1", 1.0)
ng5000 = Series("pure_fluid_ng5000", 1.0)
lapse = Series("pure_fluid_lapse_1dex", 1.0)
ng5000_lapse = Series("pure_fluid_ng5000_lapse", 1.0)
zc2_scaled = Series("zc2_scaled_time", 1.0, z_end=0.5)
zc1_scaled = Series("zc1_scaled_mass", 1.0)


def onion_csv(*command):
    """The rows of an onion subcommand's CSV output, without its # comment lines."""
    out = subprocess.run([args.onion, *command], check=True, capture_output=True, text=True).stdout
    return list(csv.DictReader(io.StringIO("".join(line + "\n" for line in out.splitlines() if not line.startswith("#")))))


wf = onion_csv("white-frenk", "--from", "7", "--to", "18.5", "--step", "0.05")
wf_m = np.array([float(r["M_total_msun"]) for r in wf])
wf_c = np.array([float(r["M_cool_msun"]) for r in wf])


def static_halo_estimate(log_m_f):
    """White & Frenk's argument on onion's own halo: the gas of the adiabatic pure-fluid collapse
    (8 M_f, z_c = 2) at z = 0 that is above 1.2e4 K and has t_cool (collisional equilibrium, at its
    own density and temperature) below t0. One run serves every M_f: at fixed z_c the densities
    do not depend on M_f, and the temperatures scale as M_f^(2/3) (§4.2). Returns M_cool in M_f."""
    run = ov.Run(ov.run(args.onion, os.path.join(ov.ROOT, "examples", "collapse.toml"),
                        os.path.join(args.out, "adiabatic_8mf"),
                        ("cooling.enabled=false", "peak.mass=8", "energy.integrator=explicit",
                         "energy.freezing=off", "output.snapshot_every=1")))
    with h5py.File(os.path.join(run.folder, "run.h5"), "r") as f:
        g = f["snapshots"][run.snapshot_names[-1]]["gas"]
        rho = g["rho"][()] * ov.code_unit(g["rho"].attrs["units"])
        temperature, dm = g["T"][()], g["dm"][()]  # dm in M_f, the cosmic mass unit
        t0 = ov.code_unit(f["history"]["t"].attrs["units"])  # the cosmic time unit
    m_f = run.summary["shell_masses"]["unit_msun"]
    rows = onion_csv("cooling-curve", "--nH", "1", "--T-min", "1e3", "--T-max", "1e11")
    log_t = np.log10([float(r["T"]) for r in rows])
    log_tc = np.log10([float(r["t_cool"]) for r in rows])  # at n_H = 1; t_cool ~ 1 / n_H at fixed T
    n_h = 0.76 * rho / 1.67262192e-24
    out = []
    for lm in log_m_f:
        t = temperature * (10.0 ** lm / m_f) ** (2.0 / 3.0)
        t_cool = 10.0 ** np.interp(np.log10(t), log_t, log_tc) / n_h
        out.append(dm[(t > 1.2e4) & (t_cool < t0)].sum())
    return np.array(out)

c = ov.Checks("Figs 11-12: cooled mass of pure-fluid and mixed collapses, z_c = 2")
for s in (pure, mixed):
    c.true(f"{s.name}: every run finished", s.finished[0] == s.finished[1], f"{s.finished[0]} of {s.finished[1]}")
t_pure, t_mixed, t_stiff = pure.transition(), mixed.transition(), stiff.transition()
print(f"transition (M_c/M_s = 0.5): pure fluid log10 M_s = {t_pure:.3f}, mixed log10 M_s/Omega_b = {t_mixed:.3f}, "
      f"pure fluid without freezing {t_stiff:.3f}")
for s, t in ((pure, t_pure), (stiff, t_stiff)):
    low = s.log_m < 8.3
    c.less(f"1. {s.name}: max M_c/M_s for M_s < 10^8.3 (paper: 0 below 10^8.5)", s.ratio[low].max() if low.any() else 0.0,
           0.05)
    c.less(f"1. {s.name}: |log10 M_s at the transition - 8.5|", abs(t - 8.5), 0.25)
    mid = (s.log_m >= t + 0.25) & (s.log_m < 11.0)
    c.true(f"2. {s.name}: M_c/M_s > 0.8 from 0.25 dex above the transition to 10^11 (paper: virtually all cools)",
           mid.any() and s.ratio[mid].min() > 0.8, f"min {s.ratio[mid].min():.3f}" if mid.any() else "no runs")
for s, t in ((pure, t_pure), (mixed, t_mixed), (stiff, t_stiff)):
    high = s.log_m > max(11.0, t + 1.0)
    mc = s.m_c[high]
    c.true(f"3. {s.name}: M_c increases with M_s above 10^11 (within 10% dips), M_c/M_s falls",
           len(mc) >= 2 and np.all(mc[1:] > 0.9 * np.maximum.accumulate(mc)[:-1]) and s.ratio[high][-1] < 0.5,
           f"M_c {mc[0]:.3g} -> {mc[-1]:.3g}, M_c/M_s -> {s.ratio[high][-1]:.3f}" if len(mc) else "no runs")
for s, paper in ((pure, 0.2), (mixed, 0.05)):
    r5 = s.ratio_at(16.0)
    c.true(f"4. {s.name}: M_c/M_s at M_s/Omega_b = 10^16 within 2x of the paper's ~{paper}", paper / 2 <= r5 <= 2 * paper,
           f"{r5:.3f}")
h_pure, h_mixed = pure.high_transition(), mixed.high_transition()
print(f"high-mass transition (M_c/M_s falls below 0.5): pure fluid log10 M_s = {h_pure:.3f}, "
      f"mixed log10 M_s/Omega_b = {h_mixed:.3f}")
c.less("5. mixed high-mass transition in log(M_s/Omega_b) - the pure fluid's (paper: lower)", h_mixed - h_pure, 0.0)
high = pure.log_m > 12.0
wf_at = np.interp(pure.log_m[high], np.log10(wf_m), wf_c)
c.true("6. pure: M_c within x2 of White & Frenk's for M_s > 10^12 (§5: they agree)",
       high.any() and np.all((pure.m_c[high] / wf_at > 0.5) & (pure.m_c[high] / wf_at < 2.0)),
       f"ratio {np.min(pure.m_c[high] / wf_at):.2f} ... {np.max(pure.m_c[high] / wf_at):.2f}")
# Why check 6 fails at 8 M_f: White & Frenk's static argument on onion's own adiabatic halo,
# printed, not checked. Its ratio to W&F is the halo's density profile against the isothermal
# sphere at the z = 0 virial density; onion's M_c over it is what the dynamics adds.
static = static_halo_estimate(np.log10(pure.m_f)) * pure.m_f
for mf, ms, mc, st in zip(pure.m_f, pure.m_s, pure.m_c, static):
    w = float(np.interp(np.log10(ms), np.log10(wf_m), wf_c))
    if ms > 1e12:
        print(f"White & Frenk: M_f = {mf:9.3g}: M_c {mc:9.3g}, W&F (isothermal sphere) {w:9.3g}, the same on onion's "
              f"adiabatic halo {st:9.3g}: halo / W&F {st / w:.2f}, M_c / halo {mc / st:.2f}")
t_zc1 = zc1.transition()
c.less("7. z_c = 1: |transition - the z_c = 2 transition|, dex", abs(t_zc1 - t_pure), 0.25 + 1e-9)
above_zc1 = zc1.log_m > t_zc1
diff = np.abs(zc1.ratio[above_zc1] - np.interp(zc1.log_m[above_zc1], pure.log_m, pure.ratio))
c.less("7. z_c = 1: max |M_c/M_s - the z_c = 2 series at the same M_s| above the transition",
       diff.max() if len(diff) else np.inf, 0.15)
# 7b. Self-similarity across z_c: the same post-shock temperatures at the same scaled time and
# scaled mass, so the same transition in M_f / (1 + z_c)^(3/2); one step of these grids.
shift = 1.5 * np.log10(1.5)
t_scaled = (zc1_scaled.transition(zc1_scaled.m_f) - shift, zc2_scaled.transition(zc2_scaled.m_f))
print(f"self-similarity: transition log10 M_f: z_c = 1 at t0 {t_scaled[0] + shift:.3f} (scaled to z_c = 2: "
      f"{t_scaled[0]:.3f}), z_c = 2 at 0.544 t0 {t_scaled[1]:.3f}, z_c = 2 at t0 {pure.transition(pure.m_f):.3f}")
c.less("7b. z_c = 1 at t0 against z_c = 2 at the same scaled time and mass: |difference of transitions in log M_f|",
       abs(t_scaled[0] - t_scaled[1]), 0.125)


def resolution_change(coarse_series, fine_series, label):
    """max |M_c(N_g = 5000) / M_c(N_g = 1000) - 1| over the common M_f where M_c(1000) > 0.1 M_f."""
    m_f = fine_series.m_f[np.isin(fine_series.m_f, coarse_series.m_f)]
    coarse = np.array([coarse_series.m_c_at(mf) for mf in m_f])
    fine = np.array([fine_series.m_c_at(mf) for mf in m_f])
    for mf, a, b in zip(m_f, coarse, fine):
        print(f"resolution{label}: M_f = {mf:9.3g}: M_c N_g = 1000 {a:9.3g}, N_g = 5000 {b:9.3g}"
              + (f" ({b / a - 1:+.3f})" if a > 0 else ""))
    cooling = coarse > 0.1 * m_f
    change = fine[cooling] / coarse[cooling] - 1.0
    return np.abs(change).max() if len(change) else np.inf


c.less("8. N_g = 5000: max |M_c / M_c(N_g = 1000) - 1| where M_c(1000) > 0.1 M_f (§4.2: essentially identical)",
       resolution_change(pure, ng5000, ""), 0.10)
c.less("8b. the same with [energy] freeze_lapse = true in both", resolution_change(lapse, ng5000_lapse, " (lapse)"), 0.10)
both = np.intersect1d(pure.m_f, stiff.m_f)
for mf in both:
    a, b = pure.m_c_at(mf), stiff.m_c_at(mf)
    print(f"robustness: M_f = {mf:9.3g}: M_c explicit+freezing {a:9.3g}, arkode-imex+accretion {b:9.3g}"
          + (f" (ratio {b / a:.3f})" if a > 0 else ""))
for s in (pure, mixed, stiff, zc1, ng5000, lapse, ng5000_lapse, zc2_scaled, zc1_scaled):
    print(f"benchmark: {s.name}: {len(s.steps)} runs, {s.steps.sum():.3g} steps, {s.wall.sum():.1f} s of run wall time")

fig, ax = plt.subplots(1, 3, figsize=(17, 4.8))
marker = {mixed: {"mfc": "none", "color": "C3", "ms": 4}, stiff: {"mfc": "none", "color": "C4", "ms": 3},
          zc1: {"mfc": "none", "color": "C2", "ms": 4}, ng5000: {"mfc": "none", "color": "C5", "ms": 5}}
for s, style, label in ((pure, "ko", r"pure fluid, $N_g$ = 1000"), (mixed, "s", r"$\Omega_b$ = 0.1, $N_g$ = 500, $N_d$ = 10$^4$"),
                        (stiff, "^", r"pure fluid, arkode-imex, no freezing"), (zc1, "d", r"pure fluid, z$_c$ = 1"),
                        (ng5000, "v", r"pure fluid, $N_g$ = 5000")):
    kw = marker.get(s, {"ms": 4})
    ax[0].plot(s.log_m, s.ratio, style, label=label, **kw)
    ax[1].loglog(s.m_s / s.omega_b, np.maximum(s.m_c, 1e4), style, label=label + r": $M_c$", **kw)
    if s in (pure, mixed):
        ax[1].loglog(s.m_s / s.omega_b, np.maximum(s.m_cd, 1e4), "x", color="C0" if s is pure else "C1", ms=4,
                     label=label.split(",")[0] + r": cooled within one $t_{dyn}$")
ax[0].axvline(8.5, color="grey", lw=0.6, ls=":")
ax[0].set(xlabel=r"$\log_{10} (M_s / \Omega_b) / M_\odot$", ylabel=r"$M_c / M_s$", ylim=(-0.05, 1.1),
          title="Fig 11: z$_c$ = 2 (dotted: the paper's transition)")
ax[0].legend(fontsize=7, loc="center left", bbox_to_anchor=(0.03, 0.32))  # the empty region below 10^12
line = np.logspace(7, 19, 10)
ax[1].loglog(line, line, "k--", lw=0.8, label=r"$M_c = M_s$ (pure fluid)")
ax[1].loglog(wf_m, np.maximum(wf_c, 1e4), "C2-", lw=1, label="White & Frenk (1991), pure fluid")
ax[1].loglog(pure.m_s, np.maximum(static, 1e4), "C2:", lw=1.2, label="the same on onion's adiabatic halo")
ax[1].set(xlabel=r"$M_s / \Omega_b$ [$M_\odot$]", ylabel=r"$M_c$ [$M_\odot$] (zero drawn at $10^4$)", title="Fig 12",
          ylim=(1e4, 1e19))
ax[1].legend(fontsize=7)
for s, style, label in ((pure, "ko-", r"$N_g$ = 1000"), (ng5000, "v-", r"$N_g$ = 5000"),
                        (lapse, "o--", r"$N_g$ = 1000, freeze_lapse"), (ng5000_lapse, "v--", r"$N_g$ = 5000, freeze_lapse")):
    ax[2].semilogx(s.m_f, s.m_c / s.m_f, style, ms=4, mfc="none" if s is not pure else None, lw=0.8, label=label)
ax[2].set(xlabel=r"$M_f$ [$M_\odot$]", ylabel=r"$M_c / M_f$",
          title="checks 8, 8b: resolution (pure fluid, 8 $M_f$ simulated)")
ax[2].legend(fontsize=7)
if args.freeze_lapse:
    fig.suptitle("every series that freezes run with [energy] freeze_lapse = true", fontsize=10)
fig.tight_layout()
path = os.path.join(args.out, "fig11.png")
fig.savefig(path, dpi=110)
ov.finish(c, path)
