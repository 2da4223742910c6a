#!/usr/bin/python3
"""Straightforward scipy implementation of ENDI's OBC closed loop (the speed reference of
issue 4, item 6): u_k = argmin over [-1,1]^2 of L(x_k + delta f(x_k, u)) by SLSQP (warm-started
at the previous input), L(x) = min over lambda of G(x; lambda) by bounded scalar minimisation
(a 36-point grid brackets the best lambda, then scipy's bounded Brent search), the exact
sample-and-hold flow of docs/theory.md 6.4 between samples. One run: delta = 0.25, T = 20, from the
paper's x0 = (-1, 0.5, 0.2, 0.1, 0.1), no noise.

Usage: scripts/scipy_obc_reference.py [--delta 0.25] [--T 20] [--repeats 1]
Prints JSON: {"seconds_per_run", "final_state", "final_norm", "L_final", "steps"}.
Needs the Debian packages python3-numpy and python3-scipy (not needed by the test suite).
"""
import argparse
import json
import math
import time

import numpy as np
from scipy.optimize import minimize, minimize_scalar


def G(x, lam):
    p1, p2, p3, e1, e2 = x
    c, s = math.cos(lam), math.sin(lam)
    ft = p1 * p1 + p2 * p2 + 2 * p3 * p3 - 2 * p3 * (p1 * c + p2 * s)
    k1 = -2 * p1 + 2 * p3 * c + 4 * p2 * p3 - 2 * p1 * p2 * c - 2 * p2 * p2 * s
    k2 = -2 * p2 + 2 * p3 * s - 4 * p1 * p3 + 2 * p1 * p1 * c + 2 * p1 * p2 * s
    return ft + 0.5 * ((e1 - k1) ** 2 + (e2 - k2) ** 2)


GRID = np.linspace(0.0, 2 * math.pi, 36, endpoint=False)


def L(x):
    vals = [G(x, lam) for lam in GRID]
    j = int(np.argmin(vals))
    h = 2 * math.pi / 36
    res = minimize_scalar(lambda lam: G(x, lam), bounds=(GRID[j] - h, GRID[j] + h),
                          method="bounded", options={"xatol": 1e-10})
    return min(res.fun, vals[j])


def f(x, u):
    return np.array([x[3], x[4], x[0] * x[4] - x[3] * x[1], u[0], u[1]])


def exact_flow(x, u, t):
    a1, a2, p3, b1, b2 = x
    g1, g2 = u[0] / 2, u[1] / 2
    c0 = a1 * b2 - a2 * b1
    c1 = 2 * (a1 * g2 - a2 * g1)
    c2 = 2 * (b1 * g2 - b2 * g1) + g1 * b2 - g2 * b1
    return np.array([a1 + b1 * t + g1 * t * t, a2 + b2 * t + g2 * t * t,
                     p3 + c0 * t + c1 * t * t / 2 + c2 * t ** 3 / 3, b1 + 2 * g1 * t, b2 + 2 * g2 * t])


def run(delta, T):
    x = np.array([-1.0, 0.5, 0.2, 0.1, 0.1])
    u = np.zeros(2)
    steps = int(round(T / delta))
    for _ in range(steps):
        res = minimize(lambda v: L(x + delta * f(x, v)), u, method="SLSQP", bounds=[(-1, 1), (-1, 1)])
        u = np.clip(res.x, -1, 1)
        x = exact_flow(x, u, delta)
    return x, steps


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--delta", type=float, default=0.25)
    ap.add_argument("--T", type=float, default=20.0)
    ap.add_argument("--repeats", type=int, default=1)
    a = ap.parse_args()
    times = []
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        x, steps = run(a.delta, a.T)
        times.append(time.perf_counter() - t0)
    print(json.dumps({"seconds_per_run": sorted(times)[len(times) // 2], "all_seconds": times,
                      "final_state": list(x), "final_norm": float(np.linalg.norm(x)),
                      "L_final": L(x), "steps": steps}))


if __name__ == "__main__":
    main()
