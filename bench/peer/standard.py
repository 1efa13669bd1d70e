"""scipy's solve_ivp on the standard problems of dea-ode's tests (crates/dea-ode/tests/problems),
written again here from their published definitions, at the same tolerances as
`cargo run --release -p dea-ode --example standard_problems`: the scipy columns of the table in
docs/performance.md.

Usage: python standard.py [RTOL]   (default 1e-8). Prints a Markdown table.
Each stiff problem is given its analytic Jacobian, as dea-ode's BDF is.
"""

import sys

import numpy as np
from scipy.integrate import solve_ivp


def vdp(t, y):
    return [y[1], ((1 - y[0] ** 2) * y[1] - y[0]) / 1e-6]


def vdp_jac(t, y):
    return [[0.0, 1.0], [(-2 * y[0] * y[1] - 1) / 1e-6, (1 - y[0] ** 2) / 1e-6]]


def rober(t, y):
    a = -0.04 * y[0] + 1e4 * y[1] * y[2]
    c = 3e7 * y[1] ** 2
    return [a, -a - c, c]


def rober_jac(t, y):
    return [[-0.04, 1e4 * y[2], 1e4 * y[1]],
            [0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1]],
            [0.0, 6e7 * y[1], 0.0]]


def hires(t, y):
    f7 = 280 * y[5] * y[7] - 1.81 * y[6]
    return [-1.71 * y[0] + 0.43 * y[1] + 8.32 * y[2] + 0.0007,
            1.71 * y[0] - 8.75 * y[1],
            -10.03 * y[2] + 0.43 * y[3] + 0.035 * y[4],
            8.32 * y[1] + 1.71 * y[2] - 1.12 * y[3],
            -1.745 * y[4] + 0.43 * y[5] + 0.43 * y[6],
            -280 * y[5] * y[7] + 0.69 * y[3] + 1.71 * y[4] - 0.43 * y[5] + 0.69 * y[6],
            f7, -f7]


def hires_jac(t, y):
    j = np.zeros((8, 8))
    j[0, :3] = [-1.71, 0.43, 8.32]
    j[1, :2] = [1.71, -8.75]
    j[2, 2:5] = [-10.03, 0.43, 0.035]
    j[3, 1:4] = [8.32, 1.71, -1.12]
    j[4, 4:7] = [-1.745, 0.43, 0.43]
    j[5, 3:8] = [0.69, 1.71, -280 * y[7] - 0.43, 0.69, -280 * y[5]]
    j[6, 5:8] = [280 * y[7], -1.81, 280 * y[5]]
    j[7, 5:8] = [-280 * y[7], 1.81, -280 * y[5]]
    return j


def bruss(t, y):
    q = y[0] ** 2 * y[1]
    return [1 + q - 4 * y[0], 3 * y[0] - q]


def bruss_jac(t, y):
    a, b = 2 * y[0] * y[1], y[0] ** 2
    return [[a - 4, b], [3 - a, -b]]


MU = 0.012277471


def arenstorf(t, s):
    x, y, vx, vy = s
    e = ((x + MU) ** 2 + y * y) ** 1.5
    m = ((x - 1 + MU) ** 2 + y * y) ** 1.5
    return [vx, vy,
            x + 2 * vy - (1 - MU) * (x + MU) / e - MU * (x - 1 + MU) / m,
            y - 2 * vx - (1 - MU) * y / e - MU * y / m]


ARENSTORF_START = [0.994, 0.0, 0.0, -2.00158510637908252240537862224]

# name, f, Jacobian, start, end, reference, atol / rtol, error floor (as in the Rust tests)
PROBLEMS = [
    ("Van der Pol, μ = 1000", vdp, vdp_jac, [2.0, 0.0], 2.0,
     [0.1706167732170483e1, -0.8928097010247975e0], 1.0, 1.0),
    ("Robertson, t = 40", rober, rober_jac, [1.0, 0.0, 0.0], 40.0,
     [0.7158270687193e0, 0.9185534764529e-5, 0.2841637457699e0], 1e-6, 0.0),
    ("Robertson, t = 1e11", rober, rober_jac, [1.0, 0.0, 0.0], 1e11,
     [0.2083340149701255e-7, 0.8333360770334713e-13, 0.9999999791665050e0], 1e-10, 0.0),
    ("HIRES", hires, hires_jac, [1.0, 0, 0, 0, 0, 0, 0, 0.0057], 321.8122,
     [0.7371312573325668e-3, 0.1442485726316185e-3, 0.5888729740967575e-4,
      0.1175651343283149e-2, 0.2386356198831331e-2, 0.6238968252742796e-2,
      0.2849998395185769e-2, 0.2850001604814231e-2], 1e-4, 0.0),
    ("Brusselator", bruss, bruss_jac, [1.5, 3.0], 20.0,
     [0.4986370712683478, 4.596780349452011], 1.0, 0.0),
    ("Arenstorf orbit", arenstorf, None, ARENSTORF_START, 17.0652165601579625588917206249,
     ARENSTORF_START, 1.0, 1.0),
]


def main():
    rtol = float(sys.argv[1]) if len(sys.argv) > 1 else 1e-8
    print(f"scipy solve_ivp, rtol {rtol:g}; atol as in the Rust tests")
    print("| problem | method | steps | f evaluations | Jacobians | LU | error |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for name, f, jac, y0, t1, ref, atol_scale, floor in PROBLEMS:
        for method in ["DOP853", "BDF", "LSODA"]:
            if jac is None and method != "DOP853":
                continue
            if method == "DOP853" and name.startswith("Robertson, t = 1e11"):
                print(f"| {name} | {method} | (not tried: stiff over 1e11) | | | | |")
                continue
            kw = {} if jac is None or method == "DOP853" else {"jac": jac}
            sol = solve_ivp(f, (0.0, t1), y0, method=method, rtol=rtol,
                            atol=rtol * atol_scale, **kw)
            if not sol.success:
                print(f"| {name} | {method} | {sol.message} | | | | |")
                continue
            y = sol.y[:, -1]
            err = max(abs(a - b) / max(abs(b), floor) for a, b in zip(y, ref))
            print(f"| {name} | {method} | {len(sol.t) - 1} | {sol.nfev} | {sol.njev} | "
                  f"{sol.nlu} | {err:.1e} |")


if __name__ == "__main__":
    main()
