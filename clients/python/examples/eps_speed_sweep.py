"""Paper 002 (column EPS), Table 2: the torque the assist motor delivers before the worm gear
('total torque required at pinion') against vehicle speed, simplified and electric models.
Run:  python3 eps_speed_sweep.py [URL] [--fast]"""
import steerlab
from _common import setup, table

url, fast = setup()
c = steerlab.Client(url)
speeds = [0, 80, 160] if fast else [0, 20, 40, 60, 80, 100, 120, 140, 160]
variants = ["simplified"] if fast else ["simplified", "electric"]
sw = c.sweep("eps", design={"type": "grid", "factors": {"variant": variants, "speed_kph": speeds}},
             metrics=["table2_torque_nm", "pinion_torque_nm", "peak_driver_torque_nm"])


def show(p):  # eta_s is None (JSON null) until a case has finished
    eta = "?" if p["eta_s"] is None else "%.1f s" % p["eta_s"]
    print("progress %d/%d, eta %s" % (p["done"] + p["failed"], p["total"], eta))


res = sw.wait(progress=show)
print()
table(res.rows(), ["variant", "speed_kph", "table2_torque_nm", "pinion_torque_nm", "peak_driver_torque_nm"])
ok = sum(1 for cs in res.cases if cs["status"] == "ok")
print("ok: %d of %d cases" % (ok, len(res.cases)))
