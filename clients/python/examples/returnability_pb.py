"""Paper 001 (§4, Table 1, Fig. 9-10): a Plackett-Burman screening of tolerance factors on
steering-wheel return-ability, ranked by percent contribution to the laterality.
Run:  python3 returnability_pb.py [URL] [--fast]"""
import steerlab
from _common import setup

url, fast = setup()
c = steerlab.Client(url)
factors = {"toe_left_deg": {"delta": 0.1}, "toe_right_deg": {"delta": 0.1},
           "camber_left_deg": {"delta": 0.5}, "camber_right_deg": {"delta": 0.5},
           "rack_friction_n": {"delta": 30}, "column_friction_nm": {"delta": 0.1},
           "gear_ratio_mm_per_rev": {"delta": 2}, "passengers": [1, 2],
           "strut_friction_left_nm": {"delta": 0.5}, "strut_friction_right_nm": {"delta": 0.5},
           "wheel_centre_left_dx_mm": {"delta": 1}, "wheel_centre_right_dx_mm": {"delta": 1}}
runs = 16 if fast else 48
sw = c.sweep("returnability", design={"type": "plackett_burman", "runs": runs, "factors": factors},
             metrics=["laterality_deg", "remaining_angle_ccw_deg", "remaining_angle_cw_deg"])
res = sw.wait()
an = res.analyses["laterality_deg"]
print("laterality_deg: mean %.4f deg over %d runs; percent contribution:" % (an["mean"], an["n"]))
for f, e in sorted(an["factors"].items(), key=lambda kv: -kv[1]["contribution_pct"]):
    print("  %-28s %8.2f %%   effect %+.4f deg" % (f, e["contribution_pct"], e["effect"]))
try:
    df = res.to_dataframe()      # with pandas: one row per run
    print("\n", df[["laterality_deg"]].describe().T)
except ImportError:
    pass
ok = sum(1 for cs in res.cases if cs["status"] == "ok")
print("ok: %d of %d cases" % (ok, len(res.cases)))
