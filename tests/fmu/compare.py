"""compare.py FMU.csv RUN.csv EVERY [--rtol RTOL] — the FMU's outputs at its communication
points against `steerlab run --csv` at the same frame rate: row k of FMU.csv is row k*EVERY of
RUN.csv, every column the same name.

Without --rtol the two must agree to 1e-9 relative: with no input set, the FMU runs the same
sl_run with the same options, so they are equal bit for bit unless threading changes
something — which this would show.

With --rtol (an input played into the FMU, the same table given whole to `steerlab run`) the
two integrate the same equations with the same input but not the same steps: the FMU's feed
horizon ends at every communication point, so the integrator stops there, and the whole run
does not. Each run's error is then its own, of the size the tolerance allows: CVODE keeps each
step's local error within rtol·|y| + atol (weighted RMS), and the error a run carries is a
small multiple of that. The difference of two such runs, measured against each channel's range
over the run (max − min of the offline channel), is allowed 100·rtol. The factor 100 covers the
accumulation of local errors over a run and channels that are differences or gains of the
states; it was fixed before the first comparison and is not to be widened to make a run pass.
A channel that does not move (range 0) must stay within 100·(rtol·|y| + 1e-12).
Prints, per channel, the largest difference relative to its range (the five largest, and the
input channels named by --show), and exits 1 on a mismatch."""
import csv
import sys

args = sys.argv[1:]
rtol = None
show = []
if "--rtol" in args:
    i = args.index("--rtol")
    rtol = float(args[i + 1])
    del args[i:i + 2]
if "--show" in args:
    i = args.index("--show")
    show = args[i + 1].split(",")
    del args[i:i + 2]
fmu = list(csv.reader(open(args[0])))
run = list(csv.reader(open(args[1])))
every = int(args[2])
if fmu[0] != run[0]:
    print("FAIL - columns differ: %s vs %s" % (fmu[0][:4], run[0][:4]))
    sys.exit(1)
rows = []
for k, row in enumerate(fmu[1:]):
    if 1 + k * every >= len(run):
        print("FAIL - the run has no row for FMU row %d" % k)
        sys.exit(1)
    rows.append(([float(x) for x in row], [float(y) for y in run[1 + k * every]]))
if len(rows) < 2:
    print("FAIL - fewer than 2 communication points")
    sys.exit(1)
if rows[-1][1][0] != float(run[-1][0]):
    print("FAIL - the FMU stopped at t = %s before the run's end %s" % (rows[-1][1][0], run[-1][0]))
    sys.exit(1)
bad, n = 0, 0
if rtol is None:
    worst = 0.0
    for a, b in rows:
        for x, y in zip(a, b):
            d = abs(x - y) / max(1.0, abs(y))
            worst = max(worst, d)
            n += 1
            bad += d > 1e-9
    print("%d values, largest relative difference %.3g, %d over 1e-9" % (n, worst, bad))
    sys.exit(1 if bad else 0)

# Ranges over the whole offline run, not only the compared rows.
cols = fmu[0]
ref = [[float(x) for x in r] for r in run[1:]]
report = []
for j in range(1, len(cols)):
    lo = min(r[j] for r in ref)
    hi = max(r[j] for r in ref)
    big = max(abs(lo), abs(hi))
    d = max(abs(a[j] - b[j]) for a, b in rows)
    n += len(rows)
    if hi > lo:
        rel = d / (hi - lo)
        ok = rel <= 100 * rtol
    else:
        rel = 0.0 if d == 0 else float("inf")
        ok = d <= 100 * (rtol * big + 1e-12)
    report.append((rel, cols[j], d, hi - lo, ok))
    bad += not ok
report.sort(reverse=True)
for rel, name, d, rng, ok in report:
    if rel == report[0][0] or name in show or not ok or report.index((rel, name, d, rng, ok)) < 5:
        print("  %-4s %-34s largest |diff| %.3g, range %.4g: %.3g of the range (allowed %.3g)"
              % ("ok" if ok else "FAIL", name, d, rng, rel, 100 * rtol))
print("%d values, %d channels, largest difference %.3g of a channel's range (%s), allowed "
      "100*rtol = %.3g; %d channel(s) over" % (n, len(cols) - 1, report[0][0], report[0][1],
                                               100 * rtol, bad))
sys.exit(1 if bad else 0)
