#!/usr/bin/python3
"""stability_step.py — the `stability` model's default step response written the way a user
would script it in SciPy, to compare with bench_stability's "step responses/s".

Same equations (lib/models/stability.c, seed 004 eq. 3 + 4 with eq. 5's trail): state
[beta, r, delta, delta'], Table 1 car, 80 km/h, caster 5 deg, trail factor 2, pneumatic trail 0,
no steering damping, kingpin-torque step 20 N·m at t = 0. Same tolerances as the model's
defaults (rtol 1e-6, atol 1e-5 x the closed-form steady yaw rate) and the same output: the
10 channels at 100 Hz for 10 s (1001 frames), computed from the solution at t_eval.

Run: /usr/bin/python3 tests/bench/scipy/stability_step.py   (Debian's python3-scipy)
Prints runs per CPU-second for Radau and LSODA and the overshoot each gives (the C model:
236.63 %), so a user sees the two solve the same problem.
"""
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

M, A, B, C1, C2, I_DELTA, R = 1600.0, 1.35, 1.30, 44950.0, 55060.0, 30.0, 0.37
L = A + B
IZ = M * A * B
V = 80 / 3.6
F = 2.0
XI = R * math.sin(math.radians(5.0))
TQ = 20.0


def rhs(t, y):
    beta, r, delta, rate = y
    f1 = C1 * (delta - beta - A * r / V)
    f2 = C2 * (B * r / V - beta)
    ay = (f1 + f2) / M
    return [ay / V - r, (A * f1 - B * f2) / IZ, rate, (TQ - F * XI * f1) / I_DELTA]


def jac(t, y):
    # the state matrix (the system is linear): what a careful user would pass
    j = np.zeros((4, 4))
    for k in range(4):
        e = [0.0] * 4
        e[k] = 1.0
        f = rhs(t, e)
        f0 = rhs(t, [0.0] * 4)
        j[:, k] = np.subtract(f, f0)
    return j


def channels(sol):
    beta, r, delta, rate = sol.y
    f1 = C1 * (delta - beta - A * r / V)
    f2 = C2 * (B * r / V - beta)
    ay = (f1 + f2) / M
    alpha1 = beta + A * r / V - delta
    return np.vstack([np.degrees(beta), np.degrees(r), np.degrees(delta), np.degrees(rate), ay,
                      np.degrees(alpha1), np.degrees(beta - B * r / V), f1, f2,
                      -F * XI * C1 * alpha1])


def main():
    r_ss = L / (F * XI * V * B * M) * TQ  # closed form, as the model's yaw_gain_ss_per_s
    t_eval = np.arange(1001) / 100.0
    J = jac(0, None)
    for method in ("Radau", "LSODA"):
        n, t0 = 0, time.process_time()
        while True:
            sol = solve_ivp(rhs, (0, 10), [0, 0, 0, 0], method=method, t_eval=t_eval,
                            rtol=1e-6, atol=1e-5 * abs(r_ss), jac=lambda t, y: J)
            ch = channels(sol)
            n += 1
            el = time.process_time() - t0
            if el > 3:
                break
        over = (ch[1].max() / math.degrees(r_ss) - 1) * 100
        print("scipy %-5s: %.1f step responses/s (CPU), nfev %d, njev %d, overshoot %.2f %% "
              "(from the 100 Hz frames)" % (method, n / el, sol.nfev, sol.njev, over))


if __name__ == "__main__":
    main()
