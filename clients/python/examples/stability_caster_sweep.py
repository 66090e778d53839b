"""Paper 004 (caster angle and steering stability), §5 and Table 3: stability, critical speed
and the minimum caster over a range of caster angles at 80 km/h.
Run:  python3 stability_caster_sweep.py [URL] [--fast]"""
import steerlab
from _common import setup, table

url, fast = setup()
c = steerlab.Client(url)
casters = [2, 3.82, 5, 8] if fast else [1, 2, 3, 3.82, 4, 5, 6, 7, 8]
sw = c.sweep("stability", design={"type": "grid", "factors": {"caster_deg": casters}},
             base={"speed_kph": 80},
             metrics=["stable", "critical_speed_kph", "min_caster_deg", "max_real_eig_per_s"])
res = sw.wait()
table(res.rows(), ["caster_deg", "stable", "critical_speed_kph", "min_caster_deg", "max_real_eig_per_s"])
try:
    import numpy as np
    stable = res.to_numpy("stable")
    print("stable from caster %.2f deg on" % np.array(res.column("caster_deg"))[stable == 1].min())
except (ImportError, ValueError):
    pass
ok = sum(1 for cs in res.cases if cs["status"] == "ok")
print("ok: %d of %d cases" % (ok, len(res.cases)))
