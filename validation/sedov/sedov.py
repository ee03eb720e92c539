"""The Sedov-Taylor point explosion, [initial] profile = "sedov".

E = 1 into the innermost zone of cold gas (rho_0 = 1, u = 1e-10) at rest, gamma = 5/3, no
gravity, zones of equal width out to r = 1.2, to t = 0.7026 (the shock then at r = 1).

The exact solution is the similarity solution of Sedov (1959) and Taylor (1950), computed
here: with xi = r/R, u = Rdot U(xi), rho = rho_0 D(xi), p = rho_0 Rdot^2 P(xi) and R ~ t^(2/5),
mass, momentum and entropy give
  (U - xi) D' + D U' = -2 D U / xi,  (U - xi) U' + P'/D = 3U/2,  P'/P - gamma D'/D = 3/(U - xi),
integrated from the strong-shock jump D = (gamma+1)/(gamma-1), U = P = 2/(gamma+1) at xi = 1
inwards; the energy E = (16 pi/25) xi_0^-5 ... fixes R = xi_0 (E t^2/rho_0)^(1/5) with
xi_0 = (25 / (16 pi I))^(1/5), I = int_0^1 xi^2 (D U^2/2 + P/(gamma - 1)) dxi. The check of
that: xi_0 = 1.15167 for gamma = 5/3 (Kamm & Timmes 2007, LA-UR-07-2849, Table 2).

At N = 200 ... 1600, both energy updates:
- compatible: the total energy conserved to 1e-10;
- compatible: the error of the shock radius (the outermost point where the density crosses
  2.5, halfway through the jump from 1 to 4) and the L1 error of the density over r < 1.2
  converge at first order, as a captured shock must: the order of each doubling within
  1 +/- 0.25 (measured 0.94-1.04), and the shock's Richardson extrapolation from 800 and 1600
  within 0.5% of R (measured 0.003%);
- paper: more than 1% of the energy lost at every N (measured 11-12%: eq 14 in the blast's
  strong shock), and its L1 error grows with N (it converges to a wrong answer).
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

args = ov.arguments(__doc__, lambda p: p.add_argument(
    "--sizes", default="200,400,800,1600",
    help="zone numbers, comma-separated (docs/energy-update.md's table: 200,...,6400)"))
here = os.path.dirname(os.path.abspath(__file__))
toml = os.path.join(here, "sedov.toml")
GAMMA, E, RHO0, T = 5.0 / 3.0, 1.0, 1.0, 0.7026
sizes = [int(n) for n in args.sizes.split(",")]


def similarity(gamma):
    """D, U, P on xi in (0, 1] (dense output) and xi_0."""
    def rhs(xi, y):
        d, u, p = y
        a = np.array([[u - xi, d, 0.0], [0.0, u - xi, 1.0 / d], [-gamma / d, 0.0, 1.0 / p]])
        b = np.array([-2.0 * d * u / xi, 1.5 * u, 3.0 / (u - xi)])
        return np.linalg.solve(a, b)
    jump = [(gamma + 1) / (gamma - 1), 2 / (gamma + 1), 2 / (gamma + 1)]
    sol = solve_ivp(rhs, (1.0, 1e-6), jump, rtol=1e-11, atol=1e-14, dense_output=True,
                    method="LSODA")
    xi = np.linspace(1e-6, 1.0, 20001)
    d, u, p = sol.sol(xi)
    integral = np.trapz(xi**2 * (0.5 * d * u**2 + p / (gamma - 1)), xi)
    return sol.sol, (25.0 / (16.0 * np.pi * integral)) ** 0.2


profile, xi0 = similarity(GAMMA)
R = xi0 * (E * T**2 / RHO0) ** 0.2


def exact_density(r):
    xi = np.clip(r / R, 1e-6, None)
    inside = xi < 1.0
    out = np.full_like(r, RHO0)
    out[inside] = RHO0 * profile(xi[inside])[0]
    return out


def measure(folder):
    run = ov.Run(folder)
    g = run.snapshot(-1)
    r = 0.5 * (g["r"][1:] + g["r"][:-1])
    rho = g["rho"]
    dr = np.diff(g["r"])
    l1 = float(np.sum(np.abs(rho - exact_density(r)) * dr) / np.sum(dr))
    return {"r": r, "rho": rho, "shock": ov.crossing_radius(r, rho, 2.5), "l1": l1,
            "energy_error": run.summary["energy_error"], "steps": run.summary["steps"],
            "wall": run.summary["wall_seconds"]}


results = ov.runs_per_update(args.onion, toml, args.out, sizes, measure)

c = ov.Checks(f"Sedov-Taylor blast, gamma = 5/3, E = 1, N = {sizes[0]} ... {sizes[-1]}")
print(f"  similarity solution: xi_0 = {xi0:.6f}, R(t = {T}) = {R:.6f}")
c.within("xi_0 of the similarity solution (Kamm & Timmes 2007: 1.15167)", xi0, 1.15167, 1e-4)
print(f"  {'update':>10} {'N':>5} {'shock':>9} {'L1 rho':>9} {'energy err':>11} {'steps':>7} {'wall s':>7}")
for (update, n), m in results.items():
    print(f"  {update:>10} {n:>5} {m['shock']:>9.5f} {m['l1']:>9.5f} {m['energy_error']:>11.3e} "
          f"{m['steps']:>7} {m['wall']:>7.2f}")
shock_err = [abs(results["compatible", n]["shock"] / R - 1) for n in sizes]
l1 = [results["compatible", n]["l1"] for n in sizes]
ov.check_updates(c, results, sizes, {"L1 density": l1, "shock radius": shock_err}, 1e-2)
paper_l1 = [results["paper", n]["l1"] for n in sizes]
c.true("paper: L1 error grows with N", all(b > a for a, b in zip(paper_l1, paper_l1[1:])),
       " -> ".join(f"{x:.4f}" for x in paper_l1))
extrapolated = 2 * results["compatible", sizes[-1]]["shock"] - results["compatible", sizes[-2]]["shock"]
c.within("compatible: extrapolated shock radius", extrapolated, R, 0.005)

fig, ax = plt.subplots(1, 2, figsize=(12, 4.8))
rr = np.linspace(1e-3, 1.2, 3000)
ov.density_panel(ax[0], results, sizes, rr, exact_density(rr), "similarity solution",
                 f"density at t = {T}")
for update, style in (("compatible", "o-"), ("paper", "s--")):
    ax[1].loglog(sizes, [results[update, n]["l1"] for n in sizes], style, label=f"{update}: L1 density")
    ax[1].loglog(sizes, [abs(results[update, n]["shock"] / R - 1) for n in sizes], style, mfc="none",
                 label=f"{update}: shock radius")
    ax[1].loglog(sizes, [results[update, n]["energy_error"] for n in sizes], style, alpha=0.4,
                 label=f"{update}: energy")
ax[1].set_xlabel("N")
ax[1].set_ylabel("relative error (L1: absolute)")
ax[1].set_title("errors against N")
ax[1].legend(fontsize=8)
fig.tight_layout()
figure = os.path.join(args.out, "sedov.png")
fig.savefig(figure, dpi=110)
ov.finish(c, figure)
