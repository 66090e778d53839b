#!/usr/bin/python3
"""nibble_run.py — the `nibble` model's default run written the way a user would script it in
SciPy, to compare with bench_nibble's "simulated s per CPU s".

Same equations as lib/models/nibble.c at its defaults (75 mph, 30 g on the left tread ring at
0°, second-order run-out 0.03 mm on both tyres at 0°/90°, elasto-plastic rack and column
friction, boost with the assist sign): the ring's order-1/order-2 spindle forces as phasors
(the 3×3 complex solve of lib/parts/rigid_ring.c), the 14 states of eq. 1–4 plus the toe modes.
Same tolerances (rtol 1e-6, atol 1e-10), the same maximum step (a twelfth of the order-2
period), 10 s, and the same outputs: the frames at 200 Hz and the 512 Hz statistics samples
from 2 s, with the RMS steering-wheel acceleration (the C model: 425.4 deg/s²).

Run: /usr/bin/python3 tests/bench/scipy/nibble_run.py   (Debian's python3-scipy; minutes)
"""
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

MPH = 0.44704
R = 0.3819
V = 75 * MPH
OM = V / R

# ring (Table 1 and the chosen foundation)
I_H, M_T, K_T, C_T, K_PHI, C_PHI, K_TZ, C_TZ = 0.4741, 6.96, 1.5e6, 320, 3e4, 12, 108593.2, 624.85
I_T = M_T * R * R


def ring_orders(m_w, th_m, r2, psi2):
    mm = np.diag([I_H, I_T + M_T * R * R, M_T])
    kk = np.array([[K_PHI, -K_PHI, 0], [-K_PHI, K_PHI + K_T * R * R, 0], [0, 0, K_T + K_TZ]])
    cc = np.array([[C_PHI, -C_PHI, 0], [-C_PHI, C_PHI + C_T * R * R, 0], [0, 0, C_T + C_TZ]])
    w1 = OM
    fimb = m_w * R * w1 * w1 * np.exp(1j * th_m)
    q1 = np.linalg.solve(kk - w1 * w1 * mm + 1j * w1 * cc, [0, R * fimb, 1j * fimb])
    z1 = K_T + 1j * w1 * C_T
    w2 = 2 * OM
    rr = r2 * np.exp(1j * psi2)
    s = rr / 2j
    z2 = K_T + 1j * w2 * C_T
    q2 = np.linalg.solve(kk - w2 * w2 * mm + 1j * w2 * cc,
                         [0, -R * (z2 - w2 * w2 * M_T) * s, (K_TZ + 1j * w2 * C_TZ) * rr])
    return (z1 * R * q1[1], z2 * (R * q2[1] + s)), (z1 * q1[2], z2 * q2[2])


FX = [None, None]
FZ = [None, None]
FX[0], FZ[0] = ring_orders(0.030, 0.0, 0.03e-3, 0.0)
FX[1], FZ[1] = ring_orders(0.0, 0.0, 0.03e-3, math.pi / 2)

# steering and suspension (nibble.md's table)
R_P = 7.5e-3
M_EFF = 3.0 + 1e-4 / R_P ** 2
M_H, I_SW = 6.0, 0.035
K_SC, C_SC, K_B, C_B, BOOST, C_D, K_H, C_H = 230, 0.25, 147, 0.3, 3e4, 1500, 2e6, 800
RACK = (5e5, 150.0, 0.5)
COL = (160.0, 0.141, 0.3)
D_X, D_Z, TRAIL, ARM, K_TR, C_TR = 30.5e-3, 5.6e-3, 45e-3, 0.130, 5e6, 200
J_TOE, K_TOE, C_TOE, K_ALPHA, RELAX = 0.8, 2000, 10, 25486, 0.45


def ep_rate(p, z, v):
    k, fs, rba = p
    zss = fs / k
    zba = rba * zss
    az = abs(z)
    if v * z <= 0 or az <= zba:
        a = 0.0
    elif az >= zss:
        a = 1.0
    else:
        a = 0.5 + 0.5 * math.sin(math.pi * (az - 0.5 * (zss + zba)) / (zss - zba))
    return v - a * abs(v) * z / zss


def rhs(t, y):
    x, vx, yh, vy, th, wth, zr, zc, dl, wdl, dr, wdr, al, ar = y
    windup = th - x / R_P
    t_sc = K_SC * windup + C_SC * (wth - vx / R_P)
    tie_l = K_TR * (x - ARM * dl) + C_TR * (vx - ARM * wdl)
    tie_r = K_TR * (x - ARM * dr) + C_TR * (vx - ARM * wdr)
    zr_dot = ep_rate(RACK, zr, vx - vy)
    f_r = RACK[0] * zr
    zc_dot = ep_rate(COL, zc, wth)
    f_sc = COL[0] * zc
    boost = BOOST * windup
    cd = C_D * (vx - vy)
    e1 = complex(math.cos(OM * t), math.sin(OM * t))
    e2 = e1 * e1
    fx = [(FX[w][0] * e1 + FX[w][1] * e2).real for w in (0, 1)]
    fz = [(FZ[w][0] * e1 + FZ[w][1] * e2).real for w in (0, 1)]
    mk_l = -(D_X * fx[0] + D_Z * fz[0])
    mk_r = D_X * fx[1] + D_Z * fz[1]
    return [vx, (-(tie_l + tie_r) - f_r + boost - cd + t_sc / R_P) / M_EFF,
            vy, (f_r - boost + cd - K_H * yh - C_H * vy) / M_H,
            wth, (-t_sc - K_B * th - C_B * wth - f_sc) / I_SW,
            zr_dot, zc_dot,
            wdl, (mk_l + ARM * tie_l - K_TOE * dl - C_TOE * wdl - TRAIL * K_ALPHA * al) / J_TOE,
            wdr, (mk_r + ARM * tie_r - K_TOE * dr - C_TOE * wdr - TRAIL * K_ALPHA * ar) / J_TOE,
            V / RELAX * (dl - al), V / RELAX * (dr - ar)]


def main():
    frames = np.arange(2001) / 200.0
    stats = np.arange(math.ceil(2 * 512), 10 * 512 + 1) / 512.0
    t_eval = np.union1d(frames, stats)
    hmax = 2 * math.pi / (2 * OM) / 12
    for method in ("Radau", "LSODA"):
        t0 = time.process_time()
        sol = solve_ivp(rhs, (0, 10), np.zeros(14), method=method, t_eval=t_eval, rtol=1e-6,
                        atol=1e-10, max_step=hmax)
        cpu = time.process_time() - t0
        if not sol.success:
            print("scipy %-5s: failed: %s (after %.1f s CPU)" % (method, sol.message, cpu))
            continue
        acc = np.array([rhs(t, y)[5] for t, y in zip(sol.t, sol.y.T) if t >= 2 - 1e-12 and
                        abs(t * 512 - round(t * 512)) < 1e-6])
        rms = math.degrees(math.sqrt(np.mean(acc ** 2)))
        print("scipy %-5s: %.2f simulated s per CPU s (10 s in %.1f s CPU), nfev %d, njev %d, "
              "RMS sw accel %.1f deg/s²" % (method, 10 / cpu, cpu, sol.nfev, sol.njev, rms))


if __name__ == "__main__":
    main()
