"""Paper 003 (tyre-nonuniformity steering nibble), Fig. 12: RMS steering-wheel acceleration
against speed for a 30 g imbalance, and the 400 deg/s^2 threshold.
Run:  python3 nibble_speed_sweep.py [URL] [--fast]"""
import steerlab
from _common import setup, table

url, fast = setup()
c = steerlab.Client(url)
speeds = [60, 75, 90] if fast else [50, 55, 60, 65, 70, 75, 80, 85, 90, 95, 100]
sw = c.sweep("nibble", design={"type": "grid", "factors": {"speed_mph": speeds}},
             base={"imbalance_left_g": 30},
             metrics=["sw_accel_rms_deg_per_s2", "above_threshold", "psd_peak_hz", "wheel_freq_hz"])
res = sw.wait()
table(res.rows(), ["speed_mph", "sw_accel_rms_deg_per_s2", "above_threshold", "psd_peak_hz", "wheel_freq_hz"])
worst = max(res.rows(), key=lambda r: r["sw_accel_rms_deg_per_s2"])
print("largest RMS %.1f deg/s^2 at %g mph" % (worst["sw_accel_rms_deg_per_s2"], worst["speed_mph"]))
# One run streamed, to plot the steering-wheel acceleration as it is computed:
with c.stream("nibble", {"speed_mph": worst["speed_mph"]}, duration_s=0.5) as s:
    frames = sum(len(b) for b in s)
print("streamed %d frames of %s at %g mph" % (frames, ", ".join(s.channels[:2]), worst["speed_mph"]))
ok = sum(1 for cs in res.cases if cs["status"] == "ok")
print("ok: %d of %d cases" % (ok, len(res.cases)))
