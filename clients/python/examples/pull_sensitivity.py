"""Paper 000 (Steering Pull Model and Its Sensitivity Analysis), §6 / Table 3: the normalised
sensitivity of the pull distance to the design parameters, one at a time around the base
vehicle. Run:  python3 pull_sensitivity.py [URL] [--fast]"""
import steerlab
from _common import setup

url, fast = setup()
c = steerlab.Client(url)
factors = ["caster_deg", "kingpin_deg", "camber_deg", "rack_friction_n", "plysteer_cw_n",
           "cornering_stiffness_n_per_deg", "bank_angle_deg", "speed_kph"]
if fast:
    factors = factors[:3]
steps = 3 if fast else 5
sw = c.sweep("pull", design={"type": "oat", "factors": {f: {"rel": 0.1, "steps": steps} for f in factors}},
             metrics=["pull_distance_m", "holding_torque_nm"])
res = sw.wait(progress=lambda p: print("progress %(done)d/%(total)d" % p))
print("\nnormalised sensitivity of pull_distance_m ((dy/y)/(dx/x) at the base):")
an = res.analyses["pull_distance_m"]["factors"]
for f in sorted(factors, key=lambda f: -abs(an[f]["sensitivity"] or 0)):
    print("  %-32s %10.4f" % (f, an[f]["sensitivity"]))
ok = sum(1 for cs in res.cases if cs["status"] == "ok")
print("ok: %d of %d cases" % (ok, len(res.cases)))
