#!/usr/bin/env python3
"""eps_scipy.py — the `eps` model's step response written in SciPy, as a user would script it,
beside the C model: the speed comparison of issue 18 (bench only; prints figures, asserts
nothing about time).

The case: the `eps` defaults (electric variant, column assist, cubic law, LuGre frictions,
100 km/h) with input_shape=step — a 50° handwheel-angle step with a 0.1 s raised-cosine rise
at 0.2 s — over 4 s. The equations are those of lib/models/eps.c, numbered as there:
(1) torsion bar, (3) assist law, (5) lower column, (6) worm-wheel node, (7) worm gear on the
motor shaft, (8) motor, (9) armature with the saturated PI voltage, (10) PI integrator with
conditional integration, (11) rack, (12) tie rods, (13) road wheels, (14) LuGre states,
(15) driver work. Same tolerances (rtol 1e-5, atol 1e-8), the same maximum step (rise/5), and
the same outputs: the 24 channels at the 200 Hz frames and the peaks on the 1000 Hz statistics
clock (solve_ivp's t_eval is the union; every channel is computed from the solution).

The C model runs in the same process through ctypes (libsteerlab.so), so both are timed by the
same clock: CPU time of this process (time.process_time), best of N, and wall time.
Usage: eps_scipy.py [LIBSTEERLAB] [N]   (default build/release/lib/libsteerlab.so, N = 3)
"""
import ctypes
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

DEG = math.pi / 180
RPM = 2 * math.pi / 60

# Parameters: the eps defaults, converted to SI as eps.c's setup() does.
AMP, DELAY, RISE = 50 * DEG, 0.2, 0.1
SPEED = 100.0
K_ASSIST, EPS_KPH, I_MAX = 19.1, 1.0, 80.0
IM, KT, R, KI, KP, L, VSUP, G, KWG, CWG = 0.00012, 0.05, 0.1, 1.0, 10.0, 7.5e-5, 12.0, 26.0, 700.0, 0.03
JH, KTS, CTS, KLC, CLC, JC = 0.04, 3 / DEG, 0.04 / RPM, 20 / DEG, 0.04 / RPM, 0.005
MR, RP = 2.0, 0.007
LARM, KTIRE, CTR, KTR, MW = 0.12, 200e3, 2000.0, 5e6, 60.0
PRE_M, PRE_RAD, VS_M, VS_RAD, ZETA = 1e-5, 1e-3, 1e-3, 1e-2, 0.5
T_END, FRAME_HZ, STATS_HZ = 4.0, 200.0, 1000.0
RTOL, ATOL = 1e-5, 1e-8


def lugre(fc, fv, mass, rot):
    """One LuGre element (Fs = Fc, as the defaults): (fc, sigma0, sigma1, fv, vs)."""
    sigma0 = fc / (PRE_RAD if rot else PRE_M)
    return (fc, sigma0, 2 * ZETA * math.sqrt(sigma0 * mass), fv, VS_RAD if rot else VS_M)


F_HW = lugre(0.15, 0.02, JH, True)
F_M = lugre(0.04, 0.01, IM, True)
F_R = lugre(150.0, 200.0, MR, False)
F_T = lugre(2000.0, 2000.0, MW, False)


def lugre_rate(f, v, z):
    return v - f[1] * abs(v) * z / f[0]                      # (14), CdW 1995 eq. (2)


def lugre_force(f, v, z):
    r = v / f[4]
    return f[1] * z + f[2] * math.exp(-r * r) * lugre_rate(f, v, z) + f[3] * v


(TH, WH, TC, WC, XR, VR, XWL, VWL, XWR, VWR, TM, WM, I, Q, ZH, ZR, ZWL, ZWR, ZM, WIN) = range(20)
N = 20


def step_input(t):
    u = (t - DELAY) / RISE
    if u >= 1:
        return AMP, 0.0, 0.0
    if u <= 0:
        return 0.0, 0.0, 0.0
    w = math.pi / RISE
    return (0.5 * AMP * (1 - math.cos(math.pi * u)), 0.5 * AMP * w * math.sin(math.pi * u),
            0.5 * AMP * w * w * math.cos(math.pi * u))


def rhs(t, y):
    th, wh, ah = step_input(t)
    ts = KTS * (th - y[TC])                                   # (1)
    tb = ts + CTS * (wh - y[WC])
    icmd = max(-I_MAX, min(I_MAX, K_ASSIST * ts ** 3 / (SPEED + EPS_KPH)))  # (3)
    fhw = lugre_force(F_HW, wh, y[ZH])
    tlc = KLC * (y[TC] - y[XR] / RP) + CLC * (y[WC] - y[VR] / RP)  # (5)
    tg = KWG * (y[TM] - G * y[TC]) + CWG * (y[WM] - G * y[WC])     # (7)
    tw = G * tg
    fm = lugre_force(F_M, y[WM], y[ZM])
    u = max(-VSUP, min(VSUP, KP * (icmd - y[I]) + KI * y[Q]))      # (9)
    fr = lugre_force(F_R, y[VR], y[ZR])
    ftl = lugre_force(F_T, y[VWL], y[ZWL])
    ftr = lugre_force(F_T, y[VWR], y[ZWR])
    trl = KTR * (y[XR] - y[XWL]) + CTR * (y[VR] - y[VWL])          # (12)
    trr = KTR * (y[XR] - y[XWR]) + CTR * (y[VR] - y[VWR])
    tdrv = JH * ah + fhw + tb                                      # (4), angle input
    e = icmd - y[I]
    wind = (u >= VSUP and e > 0) or (u <= -VSUP and e < 0)
    d = np.empty(N)
    d[TH], d[WH] = wh, ah
    d[TC], d[WC] = y[WC], (tb - tlc + tw) / JC                      # (6)
    d[XR], d[VR] = y[VR], (tlc / RP - fr - trl - trr) / MR          # (11)
    d[XWL], d[VWL] = y[VWL], (trl - KTIRE * y[XWL] - ftl) / MW      # (13)
    d[XWR], d[VWR] = y[VWR], (trr - KTIRE * y[XWR] - ftr) / MW
    d[TM], d[WM] = y[WM], (KT * y[I] - fm - tg) / IM                # (8)
    d[I] = (u - R * y[I] - KT * y[WM]) / L                          # (9)
    d[Q] = 0.0 if wind else e                                       # (10)
    d[ZM] = lugre_rate(F_M, y[WM], y[ZM])                           # (14)
    d[ZH] = lugre_rate(F_HW, wh, y[ZH])
    d[ZR] = lugre_rate(F_R, y[VR], y[ZR])
    d[ZWL] = lugre_rate(F_T, y[VWL], y[ZWL])
    d[ZWR] = lugre_rate(F_T, y[VWR], y[ZWR])
    d[WIN] = tdrv * wh                                              # (15)
    return d


def outputs(ts_, Y):
    """The channels at every output time (vectorised) and the peaks on the statistics clock."""
    th = np.array([step_input(t)[0] for t in ts_])
    sens = KTS * (th - Y[TC])
    tlc = KLC * (Y[TC] - Y[XR] / RP) + CLC * (Y[WC] - Y[VR] / RP)
    motor = KT * Y[I]
    tg = KWG * (Y[TM] - G * Y[TC]) + CWG * (Y[WM] - G * Y[WC])
    channels = {"sw_angle_deg": th / DEG, "torsion_bar_torque_nm": sens,
                "assist_current_a": Y[I], "motor_torque_nm": motor, "worm_torque_nm": G * tg,
                "pinion_torque_nm": tlc, "rack_position_mm": Y[XR] * 1e3,
                "rack_force_n": tlc / RP, "road_wheel_angle_left_deg": Y[XWL] / LARM / DEG,
                "road_wheel_angle_right_deg": Y[XWR] / LARM / DEG,
                "tie_rod_force_left_n": KTR * (Y[XR] - Y[XWL]) + CTR * (Y[VR] - Y[VWL]),
                "input_work_j": Y[WIN]}
    # every output time is a statistics-clock time (t_eval is the 1000 Hz grid)
    return channels, {"pinion_torque_nm": np.max(np.abs(tlc)),
                      "table2_torque_nm": np.max(np.abs(motor)),
                      "peak_torsion_bar_torque_nm": np.max(np.abs(sens))}


def scipy_run(method):
    t_eval = np.arange(0, int(T_END * STATS_HZ) + 1) / STATS_HZ  # includes the 200 Hz frames
    sol = solve_ivp(rhs, (0.0, T_END), np.zeros(N), method=method, t_eval=t_eval, rtol=RTOL,
                    atol=ATOL, max_step=RISE / 5)
    if not sol.success:
        raise RuntimeError(f"{method}: {sol.message}")
    channels, peaks = outputs(sol.t, sol.y)
    return sol, peaks


class CModel:
    """libsteerlab through ctypes: the same case through sl_run (frames discarded, as the
    bench does; metrics kept)."""

    def __init__(self, path):
        lib = ctypes.CDLL(path)
        lib.sl_model_find.restype = ctypes.c_void_p
        lib.sl_model_find.argtypes = [ctypes.c_char_p]
        self.lib, self.m = lib, lib.sl_model_find(b"eps")
        if not self.m:
            raise RuntimeError("eps is not registered in " + path)
        for f in ("sl_params_defaults", "sl_run_options_init"):
            getattr(lib, f).argtypes = [ctypes.c_void_p, ctypes.c_void_p]
        lib.sl_params_set_text.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_char_p,
                                           ctypes.c_char_p, ctypes.c_void_p]
        lib.sl_run.argtypes = [ctypes.c_void_p] * 6
        lib.sl_metric_index.argtypes = [ctypes.c_void_p, ctypes.c_char_p]
        self.p = (ctypes.c_double * 160)()      # SL_MAX_PARAMS
        self.met = (ctypes.c_double * 96)()     # SL_MAX_METRICS
        self.opt = ctypes.create_string_buffer(4096)  # sl_run_options (layout not needed)
        self.err = ctypes.create_string_buffer(4096)
        lib.sl_params_defaults(self.m, self.p)
        for name, text in ((b"variant", b"electric"), (b"input_shape", b"step")):
            if lib.sl_params_set_text(self.m, self.p, name, text, self.err) != 0:
                raise RuntimeError("set " + name.decode())
        lib.sl_run_options_init(self.opt, self.m)

    def run(self):
        rc = self.lib.sl_run(self.m, self.p, self.opt, None, self.met, self.err)
        if rc != 0:
            raise RuntimeError(f"sl_run failed ({rc})")
        return {n: self.met[self.lib.sl_metric_index(self.m, n.encode())]
                for n in ("pinion_torque_nm", "table2_torque_nm", "peak_torsion_bar_torque_nm",
                          "steps_count")}


def best(fn, n):
    """Best-of-n CPU and wall seconds of fn(), and its last result."""
    cpu, wall, out = math.inf, math.inf, None
    for _ in range(n):
        c0, w0 = time.process_time(), time.perf_counter()
        out = fn()
        cpu, wall = min(cpu, time.process_time() - c0), min(wall, time.perf_counter() - w0)
    return cpu, wall, out


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    lib = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "../../../build/release/lib/libsteerlab.so")
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    c = CModel(lib)
    c.run()
    reps = 50
    c_cpu, c_wall, c_met = best(lambda: [c.run() for _ in range(reps)][-1], 3)
    c_cpu, c_wall = c_cpu / reps, c_wall / reps
    print(f"eps step response, 4 s simulated, rtol {RTOL:g} atol {ATOL:g}, 200 Hz frames + 1000 Hz statistics")
    print(f"  C (CVODE BDF, sl_run): {1e3 * c_cpu:8.2f} ms CPU {1e3 * c_wall:8.2f} ms wall; "
          f"{c_met['steps_count']:.0f} steps; pinion {c_met['pinion_torque_nm']:.4f} N·m, "
          f"motor {c_met['table2_torque_nm']:.4f} N·m")
    best_cpu = math.inf
    for method in ("Radau", "LSODA"):
        cpu, wall, (sol, peaks) = best(lambda: scipy_run(method), n)
        best_cpu = min(best_cpu, cpu)
        dev = max(abs(peaks[k] / c_met[k] - 1) for k in peaks)
        print(f"  SciPy {method:6s}: {1e3 * cpu:8.1f} ms CPU {1e3 * wall:8.1f} ms wall; "
              f"{sol.nfev} rhs calls, {sol.njev} Jacobians, {sol.nlu} LU; pinion "
              f"{peaks['pinion_torque_nm']:.4f} N·m, motor {peaks['table2_torque_nm']:.4f} N·m "
              f"(max deviation from C {100 * dev:.3f} %); C is {cpu / c_cpu:.0f}x faster (CPU)")
    print(f"  C against the better SciPy method: {best_cpu / c_cpu:.0f}x (CPU time)")


if __name__ == "__main__":
    main()
