"""The scipy peer of `cargo xtask bench-peer`: the push-pull DEA model written again, from the
equations of ../shared/model-notes.md (Sun, Zhao & Zhang, Polymers 2023, 15, 1037, Eqs. 5-8
corrected), with scipy's solve_ivp, for the three tasks of the comparison:

  T1  the Fig. 6 transient: Phi_ac = 2 kV at 24.1 Hz, zeta = 0.181 N s/m, 2 s sampled at 1 kHz,
      from rest at D0, rtol 1e-8, atol 1e-12;
  T2  the Fig. 7b response: 200 frequencies from 15 to 35 Hz at 2 kV under Eq. 12's damping,
      each steady state by shooting (Newton on the period map, the monodromy matrix from the
      variational equations), rtol 1e-10, atol 1e-14, its extremes refined on the dense output;
  T3  the Fig. 7c swept sine: 0.1 Hz + 1 Hz/s for 50 s at 1 kHz under Eq. 12, rtol 1e-8: the
      response's peak (time, drive frequency) and the spectrum's peak, refined between bins.

Usage: python peer.py T1|T2|T3 [--method DOP853|LSODA]. Prints one JSON object on stdout.
Nothing here is shared with the Rust code: it is the independent implementation the
comparison checks against.
"""

import argparse
import json
import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

# The paper's actuator (SI).
A, B, L0, H0 = 0.015, 0.035, 0.028, 0.224e-3
PRE_A, PRE_P = 1.5, 1.5
MASS = 0.01516
MU, JLIM = 620e3, 538.0
EPS = 2.7 * 8.8541878128e-12
W = B - A
SCALE = 2.0 * math.pi * A * H0 * MU / MASS


def film(lam_r, lam_c):
    """f(lambda_r, lambda_c) of the force balance (model notes, Eq. 8 corrected)."""
    inv = lam_r**2 + lam_c**2 + lam_r**-2 * lam_c**-2 - 3.0
    return (lam_r / lam_c - lam_r**-3 * lam_c**-3) / (1.0 - inv / JLIM)


def g(d, phi):
    """G(D, Phi): M D'' + zeta D' + M G = 0. Works on complex D (complex-step derivative)."""
    la = PRE_A * np.sqrt(1.0 + d * d / (W * W))
    lp = PRE_P * np.sqrt(1.0 + (L0 - d) ** 2 / (W * W))
    sin_a = d / np.sqrt(d * d + W * W)
    sin_p = (L0 - d) / np.sqrt((L0 - d) ** 2 + W * W)
    active = film(la, PRE_A) - EPS * phi * phi * la * PRE_A / (MU * H0 * H0)
    return SCALE * (active * sin_a - film(lp, PRE_P) * sin_p)


def dg_dd(d, phi):
    """dG/dD by the complex step: exact to round-off."""
    h = 1e-20
    return (g(d + 1j * h, phi)).imag / h


def eq12(f):
    return 0.1229 * f * f - 5.7839 * f + 68.1729


D0 = brentq(lambda d: g(d, 0.0), 1e-6 * L0, L0 * (1 - 1e-6), xtol=1e-16, rtol=1e-15)


def sine(bias, amp, f):
    return lambda t: bias + amp * math.sin(2.0 * math.pi * f * t)


def rhs(zeta, phi):
    def f(t, y):
        return [y[1], -zeta / MASS * y[1] - g(y[0], phi(t))]

    return f


def t1(method):
    phi = sine(0.0, 2000.0, 24.1)
    t = np.linspace(0.0, 2.0, 2001)
    s = solve_ivp(rhs(0.181, phi), (0.0, 2.0), [D0, 0.0], method=method,
                  t_eval=t, rtol=1e-8, atol=1e-12)
    return {"time": t.tolist(), "displacement": (s.y[0] - D0).tolist(),
            "steps": int(s.t.size), "evaluations": int(s.nfev)}


def period_map(zeta, phi, period, x, method, rtol, atol):
    """P(x) and its Jacobian from the variational equations, over one period."""
    def f(t, y):
        p = phi(t)
        k = dg_dd(y[0], p)
        # (D, V, then the variational matrix [[dD/dx0, dD/dv0], [dV/dx0, dV/dv0]] by rows.)
        return [y[1], -zeta / MASS * y[1] - g(y[0], p),
                y[4], y[5],
                -k * y[2] - zeta / MASS * y[4], -k * y[3] - zeta / MASS * y[5]]

    y0 = [x[0], x[1], 1.0, 0.0, 0.0, 1.0]
    s = solve_ivp(f, (0.0, period), y0, method=method, rtol=rtol, atol=atol)
    end = s.y[:, -1]
    return end[:2], np.array([[end[2], end[3]], [end[4], end[5]]])


def amplitude_of(zeta, phi, period, x, method, rtol, atol):
    """Half the peak-to-peak of D over a period, extremes refined on the dense output."""
    s = solve_ivp(rhs(zeta, phi), (0.0, period), list(x), method=method, rtol=rtol,
                  atol=atol, dense_output=True)
    n = 256
    ts = np.linspace(0.0, period, n + 1)
    ds = s.sol(ts)[0]
    h = period / n

    def extreme(i, sign):
        r = minimize_scalar(lambda t: -sign * s.sol(t)[0],
                            bounds=(max(ts[i] - h, 0.0), min(ts[i] + h, period)),
                            method="bounded", options={"xatol": 1e-14 * period})
        return max(sign * ds[i], -r.fun) * sign

    hi, lo = extreme(int(np.argmax(ds)), 1.0), extreme(int(np.argmin(ds)), -1.0)
    return 0.5 * (hi - lo), float(np.mean(ds[:-1]))


def t2(method):
    rtol, atol = 1e-10, 1e-14
    freqs = np.linspace(15.0, 35.0, 200)
    x = np.array([D0, 0.0])
    out = []
    for f in freqs:
        zeta = eq12(f)
        phi = sine(0.0, 2000.0, f)
        period = 1.0 / (2.0 * f)  # no bias: the forcing goes with Phi^2
        for _ in range(30):
            p, m = period_map(zeta, phi, period, x, method, rtol, atol)
            r = p - x
            dx = np.linalg.solve(m - np.eye(2), -r)
            x = x + dx
            if abs(dx[0]) < 1e-12 * L0 and abs(dx[1]) < 1e-12 * L0 * 2 * math.pi * f:
                break
        amp, _ = amplitude_of(zeta, phi, period, x, method, rtol, atol)
        out.append(amp)
    return {"frequency": freqs.tolist(), "amplitude": out}


def t3(method):
    f0, k, rate, duration = 0.1, 1.0, 1000.0, 50.0

    def phi(t):
        return 2000.0 * math.sin(2.0 * math.pi * (f0 * t + 0.5 * k * t * t))

    def f(t, y):
        fr = f0 + k * t
        return [y[1], -eq12(fr) / MASS * y[1] - g(y[0], phi(t))]

    t = np.linspace(0.0, duration, int(duration * rate) + 1)
    s = solve_ivp(f, (0.0, duration), [D0, 0.0], method=method, t_eval=t, rtol=1e-8,
                  atol=1e-12)
    d = s.y[0]
    i = int(np.argmax(np.abs(d - D0)))
    x = d - d.mean()
    mags = 2.0 * np.abs(np.fft.rfft(x)) / d.size
    freqs = np.arange(mags.size) * rate / d.size
    j = 1 + int(np.argmax(mags[1:]))
    a, b, c = mags[j - 1], mags[j], mags[j + 1]
    shift = 0.5 * (a - c) / (a - 2 * b + c)
    return {"peak_time": float(t[i]), "peak_drive_frequency": f0 + k * float(t[i]),
            "spectral_peak": float(freqs[j] + shift * (freqs[1] - freqs[0]))}


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("task", choices=["T1", "T2", "T3"])
    ap.add_argument("--method", default="DOP853", choices=["DOP853", "LSODA"])
    a = ap.parse_args()
    print(json.dumps({"T1": t1, "T2": t2, "T3": t3}[a.task](a.method)))
