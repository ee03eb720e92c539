"""The exact orbits of cold, radial shells that never cross (§3.3): the cycloid.

A shell starting at r_i with velocity v_i around a constant interior mass M has the energy
E = v_i^2/2 - M/r_i. A bound one (E < 0) follows r = A (1 - cos eta), t - t0 = B (eta - sin eta),
with A = M / (2|E|), B = M / (2|E|)^(3/2); the phase eta_i of the start, and so t0, follow from
r_i and the sign of v_i. It reaches r = 0 at eta = 2 pi (and stays there: it has fallen into
the central point mass). Everything is vectorised over shells.
"""
import numpy as np


def cycloid(r_i, v_i, M, t_i):
    """(A, B, t0) of every shell; all shells must be bound."""
    E = 0.5 * v_i**2 - M / r_i
    if np.any(E >= 0):
        raise ValueError("unbound shell: the cycloid needs E < 0")
    A = M / (-2.0 * E)
    B = M / (-2.0 * E) ** 1.5
    eta_i = np.arccos(np.clip(1.0 - r_i / A, -1.0, 1.0))
    eta_i = np.where(v_i >= 0, eta_i, 2.0 * np.pi - eta_i)  # falling in: past turnaround
    t0 = t_i - B * (eta_i - np.sin(eta_i))
    return A, B, t0


def phase(tau):
    """eta in [0, 2 pi] with eta - sin(eta) = tau, tau in [0, 2 pi]. Newton on the half
    eta <= pi, from the series start eta = (6 tau)^(1/3) (exact as tau -> 0) or tau + sin(tau);
    the other half by the symmetry eta -> 2 pi - eta, tau -> 2 pi - tau, so that shells about to
    reach the centre (tau -> 2 pi) are solved as accurately as those just starting."""
    tau = np.asarray(tau, dtype=float)
    late = tau > np.pi
    x = np.where(late, 2.0 * np.pi - tau, tau)  # in [0, pi]
    eta = np.where(x < 1.0, np.cbrt(6.0 * x), x + np.sin(x))
    for _ in range(50):
        d = 1.0 - np.cos(eta)
        step = np.where(d > 0.0, (eta - np.sin(eta) - x) / np.where(d > 0.0, d, 1.0), 0.0)
        eta = np.clip(eta - step, 0.0, np.pi)
    return np.where(late, 2.0 * np.pi - eta, eta)


def position(A, B, t0, t):
    """(r, v, collapsed) of every shell at time t; a collapsed shell has r = v = 0."""
    tau = (t - t0) / B
    collapsed = tau >= 2.0 * np.pi
    eta = phase(np.clip(tau, 0.0, 2.0 * np.pi))
    one_minus_cos = 1.0 - np.cos(eta)
    collapsed |= one_minus_cos <= 0.0  # eta = 2 pi to rounding
    safe = np.where(collapsed, 1.0, one_minus_cos)
    r = np.where(collapsed, 0.0, A * one_minus_cos)
    v = np.where(collapsed, 0.0, A * np.sin(eta) / (B * safe))
    return r, v, collapsed


def turnaround_shell(A, B, t0, t):
    """Index of the shell turning around at t (eta = pi), with shells ordered outwards."""
    t_ta = t0 + np.pi * B
    return int(np.argmin(np.abs(t_ta - t)))
