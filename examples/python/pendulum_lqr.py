# %% [markdown]
# # An inverted pendulum with an LQR quadratic CLF, certified from Python
#
# The upright pendulum x1' = x2, x2' = a sin(x1) + u with a = 1/2 and |u| <= 1 is unstable
# without control. Its linearisation at 0 gives an LQR Riccati matrix P (Q = I, R = 1); the
# quadratic form L(x) = x^T P x is the CLF candidate. bounds_check certifies, with interval
# arithmetic, that the optimisation-based controller (OBC) in sample-and-hold drives every state
# of |x| <= S into |x| <= s, and says with which sampling period and error bounds.
#
# Run as a script (`PYTHONPATH=build/python python3 examples/python/pendulum_lqr.py`) or cell
# by cell in a notebook. scipy, sympy and matplotlib are used when installed.

# %%
import argparse
import math
import os
from fractions import Fraction

import numpy as np

import bounds_check as bc

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--out", default="pendulum_lqr_out", help="folder for the report, JSON and plot")
args, _ = parser.parse_known_args()
os.makedirs(args.out, exist_ok=True)

# %% [markdown]
# ## The LQR matrix: from scipy when present, otherwise in closed form
#
# For A = [[0, 1], [a, 0]], B = [0, 1]^T, Q = I, R = 1 the Riccati equation
# A^T P + P A - P B B^T P + Q = 0 solves by hand: p12 = a + sqrt(a^2 + 1),
# p22 = sqrt(2 p12 + 1), p11 = p22 sqrt(a^2 + 1).

# %%
a = 0.5
A = np.array([[0.0, 1.0], [a, 0.0]])
B = np.array([[0.0], [1.0]])
try:
    from scipy.linalg import solve_continuous_are
    P = solve_continuous_are(A, B, np.eye(2), np.eye(1))
    source = "scipy.linalg.solve_continuous_are"
except ImportError:
    p12 = a + math.sqrt(a * a + 1)
    p22 = math.sqrt(2 * p12 + 1)
    P = np.array([[p22 * math.sqrt(a * a + 1), p12], [p12, p22]])
    source = "closed form"
P = (P + P.T) / 2
residual = A.T @ P + P @ A - P @ B @ B.T @ P + np.eye(2)
print(f"P ({source}) =\n{P}\nRiccati residual {np.abs(residual).max():.1e}")

# %% [markdown]
# ## The problem
#
# The CLF text is x^T P x with P's doubles written exactly (bounds_check.quadratic_form). The
# dynamics use sympy when it is installed (a = 1/2 as an exact rational), strings otherwise.

# %%
clf = bc.quadratic_form(P, ["x1", "x2"])
# Start and target radii. With S = 1/2 the sublevel set {L <= Lhat} reaches states where
# |u| <= 1 cannot make L decrease, and the tool REFUTES with such a state; S = 3/10 certifies.
S_radius, s_radius = Fraction(3, 10), Fraction(1, 10)
try:
    import sympy
    x1, x2, u = sympy.symbols("x1 x2 u")
    dynamics = [x2, sympy.Rational(1, 2) * sympy.sin(x1) + u]
    state, inputs = [x1, x2], [u]
except ImportError:
    dynamics = ["x2", "sin(x1)/2 + u"]
    state, inputs = ["x1", "x2"], ["u"]
problem = bc.Problem(name="pendulum_lqr", state=state, input=inputs, input_box=[(-1, 1)],
                     dynamics=dynamics, clf=clf,
                     defaults={"S": S_radius, "s": s_radius, "delta": Fraction(1, 10)})
print(problem, "control affine:", problem.control_affine)

# %% [markdown]
# ## Certification
#
# Strings and Fractions are real numbers (enclosed outward); floats are the doubles they hold.

# %%
result = bc.certify(problem, method="obc", budget_seconds=30.0)
print("verdict:", result.verdict, result.reason)
for name in ("Lhat", "Sstar", "LipL", "Mtilde", "sstar", "wbar"):
    lo, hi = result.quantities[name]
    print(f"  {name:7s} in [{lo:.6g}, {hi:.6g}]")
if result.certified:
    c = result.certified
    print(f"certified: delta = {c['delta']:.3g}, ebar <= {c['ebar']:.3g}, qbar <= {c['qbar']:.3g}")
if result.counterexample is not None:
    print("counterexample x =", result.counterexample["x"])

json_path = os.path.join(args.out, "pendulum_lqr.json")
html_path = os.path.join(args.out, "pendulum_lqr.html")
result.write_json(json_path)
result.write_report(html_path)
print("wrote", json_path, "and", html_path, "(+ .md)")

# %% [markdown]
# ## Simulation (double arithmetic: an illustration, not evidence)

# %%
sim = bc.simulate(problem, method="obc", delta=0.05, runs=8, T=10.0, S=float(S_radius), seed=1)
print(f"simulate: M = {sim.M:.3g}, D = {sim.D:.3g}; final norms",
      np.round(np.linalg.norm(sim.x_final, axis=1), 4))

# %% [markdown]
# ## The certified region (when matplotlib is installed)
#
# Start ball |x| <= S, target ball |x| <= s, the sublevel set {L <= Lhat} the certificate works
# in, and the simulated trajectories.

# %%
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
    print("matplotlib not installed: plot skipped")
if plt is not None:
    S, s = float(S_radius), float(s_radius)
    Lhat = result.quantities["Lhat"].hi
    g = np.linspace(-0.6, 0.6, 241)
    X1, X2 = np.meshgrid(g, g)
    Lg = P[0, 0] * X1 ** 2 + 2 * P[0, 1] * X1 * X2 + P[1, 1] * X2 ** 2
    fig, ax = plt.subplots(figsize=(6, 6))
    ax.contour(X1, X2, Lg, levels=[Lhat], colors="tab:orange")
    t = np.linspace(0, 2 * np.pi, 200)
    ax.plot(S * np.cos(t), S * np.sin(t), color="tab:green", label=f"|x| = S = {S:g}")
    ax.plot(s * np.cos(t), s * np.sin(t), color="tab:blue", label=f"|x| = s = {s:g}")
    for traj in sim.trajectories:
        ax.plot(traj[:, 0], traj[:, 1], color="0.4", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x1")
    ax.set_ylabel("x2")
    ax.set_title(f"pendulum, OBC: {result.verdict} (orange: L = Lhat)")
    ax.legend(loc="upper right")
    png = os.path.join(args.out, "pendulum_lqr.png")
    fig.savefig(png, dpi=120)
    print("wrote", png)

# %%
# As a script (ctest PythonExamplePendulum), the example fails when the certificate is lost.
if __name__ == "__main__" and result.verdict != "CERTIFIED":
    raise SystemExit(f"expected CERTIFIED, got {result.verdict} ({result.reason})")
