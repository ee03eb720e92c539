"""Fits the polynomials of log2_poly and exp2_poly (src/cooling/fast_math.hpp) by the Remez
exchange algorithm and prints their coefficients and minimax errors.

  log2(1 + f) ~ sum_k a_k f^k, k = 0..11, on [sqrt(1/2) - 1, sqrt(2) - 1], absolute error
  2^f         ~ sum_k b_k f^k, k = 0..7, on [-1/2, 1/2], relative error

Odd degrees on purpose: the minimax error then equioscillates with the same sign at both ends
of the interval, so that log2 (whose argument is reduced into [sqrt(1/2), sqrt(2)) by its
exponent) and 2^x (reduced into [-1/2, 1/2] by rounding) are continuous where the reduction
switches, up to rounding of the coefficients (1e-16): the cooling table's interpolant stays
continuous in u.

usage: python3 tools/fit_fast_math.py   (needs numpy and mpmath; Debian: python3-mpmath)
"""
import mpmath as mp
import numpy as np

mp.mp.dps = 50


def remez(target, weight, degree, a, b, iterations=50, grid=200001):
    """Minimax polynomial of `degree` for target (mpmath function) under the error weight;
    returns the coefficients (mpf, lowest first) and the leveled error."""
    n = degree + 1
    ref = [mp.mpf(a) + (mp.mpf(b) - a) * (1 - mp.cos(mp.pi * i / n)) / 2 for i in range(n + 1)]
    xs = np.linspace(a, b, grid)
    exact = np.array([float(target(mp.mpf(x))) for x in xs])
    w = np.array([float(weight(mp.mpf(x))) for x in xs])
    for _ in range(iterations):
        m = mp.matrix(n + 1, n + 1)
        rhs = mp.matrix(n + 1, 1)
        for i, x in enumerate(ref):
            for j in range(n):
                m[i, j] = x**j
            m[i, n] = (-1) ** i / weight(x)
            rhs[i] = target(x)
        sol = mp.lu_solve(m, rhs)
        coef = [sol[j] for j in range(n)]
        err = w * (exact - np.polyval([float(c) for c in reversed(coef)], xs))
        runs = np.concatenate([[0], np.flatnonzero(np.diff(np.sign(err)) != 0) + 1, [len(xs)]])
        ext = [lo + int(np.argmax(np.abs(err[lo:hi]))) for lo, hi in zip(runs[:-1], runs[1:])]
        while len(ext) > n + 1:  # drop the smaller end
            ext.pop(0 if abs(err[ext[0]]) < abs(err[ext[-1]]) else -1)
        ref = [mp.mpf(xs[i]) for i in ext]
        if np.max(np.abs(err)) < 1.0001 * np.min(np.abs(err[ext])):
            break
    return coef, abs(sol[n])


def report(name, coef, level, check):
    print(f"{name}: minimax error {mp.nstr(level, 3)}; with the coefficients rounded to double, "
          f"{check:.3g} on a grid")
    for k, c in enumerate(coef):
        print(f"  c{k} = {float(c).hex()}  // {mp.nstr(c, 17)}")


def main():
    lo, hi = float(1 / mp.sqrt(2) - 1), float(mp.sqrt(2) - 1)
    coef, level = remez(lambda f: mp.log(1 + f) / mp.log(2), lambda f: 1, 11, lo, hi)
    f = np.linspace(lo, hi, 100001)
    check = np.max(np.abs(np.polyval([float(c) for c in reversed(coef)], f) - np.log2(1 + f)))
    report("log2(1 + f), absolute", coef, level, check)
    coef, level = remez(lambda f: mp.power(2, f), lambda f: mp.power(2, -f), 7, -0.5, 0.5)
    f = np.linspace(-0.5, 0.5, 100001)
    check = np.max(np.abs(np.polyval([float(c) for c in reversed(coef)], f) / np.exp2(f) - 1))
    report("2^f, relative", coef, level, check)


if __name__ == "__main__":
    main()
