"""compare.py FMU.csv RUN.csv EVERY [--rtol RTOL --ref REF.csv] [--show NAMES] — the FMU's
outputs at its communication points against `steerlab run --csv` at the same frame rate: row k
of FMU.csv is row k*EVERY of RUN.csv (and of REF.csv), every column the same name.

Without --rtol the two must agree to 1e-9 relative: with no input set, the FMU runs the same
sl_run with the same options, so they are equal bit for bit unless threading changes
something — which this would show.

With --rtol (an input played into the FMU, the same table given whole to `steerlab run`) the
two integrate the same equations with the same input but not the same steps: the FMU's feed
horizon ends at every communication point, so its integrator stops there too, and the whole
run's does not. Each run then has its own error, of the size its tolerances allow: CVODE keeps
each step's local error within rtol·|y| + atol (weighted RMS), and a run's global error is a
small multiple of that. Two checks, differences measured against each channel's range over
the offline run (max − min):
  1. |FMU − run| <= 100·rtol of the range. The factor covers the accumulation of local errors
     over a run and channels that are gains or differences of the states. It was fixed
     before the first comparison; it is not to be widened to make a run pass. (A channel
     that does not move, range 0, must stay within 100·(rtol·|y| + 1e-12).)
  2. Tolerance level, measured: REF.csv is the same request at rtol 1e-10, atol 1e-13, so
     |run − REF| is the offline run's own error at its tolerances (atol included, which sets
     stability's: 1e-5 of its steady yaw rate). The FMU's own error |FMU − REF|, the largest
     over the channels, must be at most 3 times the run's (the factor of unit.test_input's
     FMU-style steps): playing the input step by step costs no accuracy beyond the
     tolerances'. Check 1 alone could not tell a tolerance-level difference from a small
     defect when the run's own error is close to 100·rtol.
Prints, per channel, the largest difference relative to its range (the five largest, and the
channels named by --show), and exits 1 on a mismatch."""
import csv
import sys

args = sys.argv[1:]
rtol = None
show = []
refpath = None
if "--ref" in args:
    i = args.index("--ref")
    refpath = args[i + 1]
    del args[i:i + 2]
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
spans = []
for j in range(1, len(cols)):
    lo = min(r[j] for r in ref)
    hi = max(r[j] for r in ref)
    spans.append((hi - lo, max(abs(lo), abs(hi))))


def largest(pairs, j):
    return max(abs(a[j] - b[j]) for a, b in pairs)


report = []
for j in range(1, len(cols)):
    rng, big = spans[j - 1]
    d = largest(rows, j)
    n += len(rows)
    if rng > 0:
        rel = d / rng
        ok = rel <= 100 * rtol
    else:
        rel = 0.0 if d == 0 else float("inf")
        ok = d <= 100 * (rtol * big + 1e-12)
    report.append((rel, cols[j], d, rng, ok))
    bad += not ok
report.sort(reverse=True)
for i, (rel, name, d, rng, ok) in enumerate(report):
    if i < 5 or name in show or not ok:
        print("  %-4s %-34s largest |diff| %.3g, range %.4g: %.3g of the range (allowed %.3g)"
              % ("ok" if ok else "FAIL", name, d, rng, rel, 100 * rtol))
print("%d values, %d channels, largest |FMU - run| %.3g of a channel's range (%s), allowed "
      "100*rtol = %.3g; %d channel(s) over" % (n, len(cols) - 1, report[0][0], report[0][1],
                                               100 * rtol, bad))
if refpath:
    rr = list(csv.reader(open(refpath)))
    if rr[0] != cols or len(rr) != len(run):
        print("FAIL - the reference run has other columns or rows")
        sys.exit(1)
    refrows = [[float(x) for x in rr[1 + k * every]] for k in range(len(rows))]
    e_run = e_fmu = (0.0, "")
    for j in range(1, len(cols)):
        rng = spans[j - 1][0]
        if rng <= 0:
            continue
        er = max(abs(b[j] - c[j]) for (a, b), c in zip(rows, refrows)) / rng
        ef = max(abs(a[j] - c[j]) for (a, b), c in zip(rows, refrows)) / rng
        e_run, e_fmu = max(e_run, (er, cols[j])), max(e_fmu, (ef, cols[j]))
    ok = e_fmu[0] <= 3 * e_run[0] + 1e-12
    bad += not ok
    print("  %-4s own error against rtol 1e-10: the run's %.3g of a range (%s), the FMU's %.3g "
          "(%s), allowed 3 x the run's" % ("ok" if ok else "FAIL", e_run[0], e_run[1],
                                           e_fmu[0], e_fmu[1]))
sys.exit(1 if bad else 0)
