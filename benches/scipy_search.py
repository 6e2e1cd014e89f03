#!/usr/bin/env python3
"""Hand-written SciPy baseline for one mechnet candidate.

This is the script a user would write *instead of* mechnet to optimise a
single, fixed strut layout for the Smith & Wang (2004) quarter car:

    Q(s) = k/s + Y_b(s),   network "k | ((k2 | c) -- b)"

i.e. a spring k in parallel with a branch made of (spring k2 parallel damper c)
in series with an inerter b.  The static stiffness k = 60 kN/m is fixed; the
branch carries no static force because of the series inerter.

Objective: minimise J1 (RMS body acceleration) subject to J3 (RMS dynamic tyre
load) not exceeding J3 of the conventional strut (60 kN/m spring parallel to a
3 kN*s/m damper).  Both indices are computed from a state-space model driven by
road velocity (white noise), with the H2 norm obtained from a continuous
Lyapunov equation.

The optimiser is scipy.optimize.minimize(method="SLSQP") with SciPy's default
finite-difference gradients and default tolerances, run from three starts.
The whole three-start optimisation (= one candidate) is timed repeatedly.
"""

# Single-threaded BLAS/LAPACK, set before numpy is imported.
import os

os.environ["OMP_NUM_THREADS"] = "1"
os.environ["OPENBLAS_NUM_THREADS"] = "1"
os.environ["MKL_NUM_THREADS"] = "1"

import platform  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402
from scipy.linalg import solve_continuous_lyapunov  # noqa: E402
from scipy.optimize import minimize  # noqa: E402
from scipy.stats import qmc  # noqa: E402

# ---------------------------------------------------------------------------
# Quarter-car data (Smith & Wang 2004), SI units
# ---------------------------------------------------------------------------
MS = 250.0        # sprung mass [kg]
MU = 35.0         # unsprung mass [kg]
KT = 150e3        # tyre stiffness [N/m] (no tyre damping)
KAPPA = 5e-7      # road roughness [m^3/cycle]
V = 25.0          # vehicle speed [m/s]
K_STATIC = 60e3   # fixed static strut stiffness [N/m]

# J = 2*pi*sqrt(kappa*V) * ||T(s)/s||_2, with ||.||_2 = ((1/2pi) int |.|^2 dw)^(1/2)
ROAD_GAIN = 2.0 * np.pi * np.sqrt(KAPPA * V)

# Bounds on the design variables (optimised in natural logarithms)
NAMES = ("k2", "c", "b")
UNITS = ("N/m", "N*s/m", "kg")
LO = np.array([10e3, 300.0, 1.0])
HI = np.array([1000e3, 30e3, 500.0])
LOG_BOUNDS = list(zip(np.log(LO), np.log(HI)))

N_REPEATS = 20    # timed repetitions of the whole three-start optimisation
LHS_SEED = 0      # seed for the two extra (Latin-hypercube) starting points

# Number of model evaluations (build state space + solve one Lyapunov equation)
N_EVALS = 0


def h2_indices(A, B, C):
    """Return ROAD_GAIN * ||C (sI - A)^-1 B||_2 for each row of C.

    With P the controllability Gramian, A P + P A^T + B B^T = 0, the squared
    H2 norm of output i is (C P C^T)_ii.
    """
    P = solve_continuous_lyapunov(A, -B @ B.T)
    return ROAD_GAIN * np.sqrt(np.diag(C @ P @ C.T))


def indices_conventional(k, c):
    """(J1, J3) for the conventional strut Q(s) = k/s + c.

    States: x = [zs - zu, zu - zr, vs, vu]; input w = road velocity dzr/dt.
    Outputs: body acceleration dvs/dt and tyre load kt*(zu - zr).
    """
    global N_EVALS
    N_EVALS += 1
    A = np.array([
        [0.0, 0.0, 1.0, -1.0],
        [0.0, 0.0, 0.0, 1.0],
        [-k / MS, 0.0, -c / MS, c / MS],
        [k / MU, -KT / MU, c / MU, -c / MU],
    ])
    B = np.array([[0.0], [-1.0], [0.0], [0.0]])
    C = np.array([
        A[2],                          # body acceleration (no feed-through)
        [0.0, KT, 0.0, 0.0],           # dynamic tyre load
    ])
    return h2_indices(A, B, C)


def indices_layout(k2, c, b, k=K_STATIC):
    """(J1, J3) for Q(s) = k/s + Y_b(s), branch = (k2 | c) in series with b.

    States: x = [x1, x2, x3, x4, vs, vu]
      x1 = zs - zu       strut deflection (spring k)
      x2 = zu - zr       tyre deflection
      x3 = deflection across (k2 | c)
      x4 = relative velocity across the inerter b
    The branch force F_b = k2*x3 + c*dx3/dt = b*dx4/dt, and the branch
    velocities add up: dx3/dt + x4 = vs - vu.  Strut force F = k*x1 + F_b
    acts to push the body up / wheel down against relative velocity.
    Input w = road velocity.
    """
    global N_EVALS
    N_EVALS += 1
    # dx3/dt = vs - vu - x4, so F_b = k2*x3 + c*(vs - vu - x4); row for F:
    F = np.array([k, 0.0, k2, -c, c, -c])
    A = np.array([
        [0.0, 0.0, 0.0, 0.0, 1.0, -1.0],   # dx1/dt = vs - vu
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],    # dx2/dt = vu - w
        [0.0, 0.0, 0.0, -1.0, 1.0, -1.0],  # dx3/dt = vs - vu - x4
        (F - np.array([k, 0.0, 0.0, 0.0, 0.0, 0.0])) / b,  # dx4/dt = F_b / b
        -F / MS,                                             # dvs/dt = -F/ms
        (F - np.array([0.0, KT, 0.0, 0.0, 0.0, 0.0])) / MU,  # dvu/dt = (F - kt*x2)/mu
    ])
    B = np.array([[0.0], [-1.0], [0.0], [0.0], [0.0], [0.0]])
    C = np.array([
        A[4],                                   # body acceleration
        [0.0, KT, 0.0, 0.0, 0.0, 0.0],          # dynamic tyre load
    ])
    return h2_indices(A, B, C)


# J3 limit: the conventional strut, computed once with the same code.
J1_CONV, J3_LIMIT = indices_conventional(K_STATIC, 3000.0)


def objective(z):
    """J1 as a function of z = log([k2, c, b])."""
    return indices_layout(*np.exp(z))[0]


def constraint(z):
    """Normalised tyre-load constraint 1 - J3/J3_limit >= 0."""
    return 1.0 - indices_layout(*np.exp(z))[1] / J3_LIMIT


def starting_points():
    """Centre of the log box plus two seeded Latin-hypercube points."""
    lo, hi = np.log(LO), np.log(HI)
    centre = 0.5 * (lo + hi)
    lhs = qmc.LatinHypercube(d=3, seed=LHS_SEED).random(2)
    return [centre] + [lo + u * (hi - lo) for u in lhs]


STARTS = starting_points()


def optimise_candidate():
    """One candidate: three-start SLSQP, keep the best feasible result."""
    best = None
    for z0 in STARTS:
        res = minimize(
            objective,
            z0,
            method="SLSQP",
            bounds=LOG_BOUNDS,
            constraints=[{"type": "ineq", "fun": constraint}],
        )
        feasible = constraint(res.x) >= -1e-9
        if feasible and (best is None or res.fun < best.fun):
            best = res
    return best


def main():
    global N_EVALS

    # Untimed warm-up (imports, caches), then the timed repetitions.
    optimise_candidate()

    times_ms, evals = [], []
    best = None
    for _ in range(N_REPEATS):
        N_EVALS = 0
        t0 = time.perf_counter()
        best = optimise_candidate()
        t1 = time.perf_counter()
        times_ms.append(1e3 * (t1 - t0))
        evals.append(N_EVALS)

    med_ms = statistics.median(times_ms)
    min_ms = min(times_ms)
    n_eval = statistics.median(evals)

    params = np.exp(best.x)
    j1, j3 = indices_layout(*params)

    print(f"python {platform.python_version()}, numpy {np.__version__}, "
          f"scipy {scipy.__version__}")
    print("layout: k | ((k2 | c) -- b), k = 60 kN/m fixed; SLSQP, 3 starts, "
          "finite-difference gradients")
    print(f"conventional strut (60 kN/m | 3 kN*s/m): J1 = {J1_CONV:.6f} m/s^2, "
          f"J3 = {J3_LIMIT:.6f} N")
    print(f"repeats: {N_REPEATS}")
    print(f"time per candidate: median {med_ms:.3f} ms, min {min_ms:.3f} ms")
    print(f"model evaluations per candidate: {n_eval:g} "
          f"(min {min(evals)}, max {max(evals)})")
    print(f"time per evaluation: median {1e3 * med_ms / n_eval:.2f} us, "
          f"min {1e3 * min_ms / n_eval:.2f} us")
    print(f"optimum J1 = {j1:.6f} m/s^2 "
          f"({100.0 * (1.0 - j1 / J1_CONV):.2f}% below conventional)")
    print(f"optimum J3 = {j3:.6f} N (limit {J3_LIMIT:.6f} N)")
    for name, unit, val in zip(NAMES, UNITS, params):
        print(f"  {name} = {val:.6g} {unit}")


if __name__ == "__main__":
    main()
