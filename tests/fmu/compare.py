"""compare.py FMU.csv RUN.csv EVERY — the FMU's outputs at its communication points against
`steerlab run --csv` at the same frame rate: row k of FMU.csv is row k*EVERY of RUN.csv;
every column the same name and value. Values must agree to 1e-9 relative (the FMU runs the
same sl_run with the same options, so they are equal bit for bit unless threading changes
something — which this would show). Prints the largest difference; exit 1 on a mismatch."""
import csv
import sys

fmu = list(csv.reader(open(sys.argv[1])))
run = list(csv.reader(open(sys.argv[2])))
every = int(sys.argv[3])
if fmu[0] != run[0]:
    print("FAIL - columns differ: %s vs %s" % (fmu[0][:4], run[0][:4]))
    sys.exit(1)
worst, bad, n = 0.0, 0, 0
for k, row in enumerate(fmu[1:]):
    ref = run[1 + k * every] if 1 + k * every < len(run) else None
    if ref is None:
        print("FAIL - the run has no row for FMU row %d" % k)
        sys.exit(1)
    for a, b in zip(row, ref):
        x, y = float(a), float(b)
        d = abs(x - y) / max(1.0, abs(y))
        worst = max(worst, d)
        n += 1
        if d > 1e-9:
            bad += 1
print("%d values, largest relative difference %.3g, %d over 1e-9" % (n, worst, bad))
sys.exit(1 if bad or len(fmu) < 3 else 0)
