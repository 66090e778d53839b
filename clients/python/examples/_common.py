"""Shared by the example scripts: the daemon's address (argv[1] or STEERLAB_URL, default
http://127.0.0.1:8080) and --fast (the small settings the tests use)."""
import os
import sys


def setup():
    args = [a for a in sys.argv[1:] if a != "--fast"]
    url = args[0] if args else os.environ.get("STEERLAB_URL", "http://127.0.0.1:8080")
    return url, "--fast" in sys.argv[1:]


def table(rows, cols, fmt="%12.5g"):
    """Prints rows (dicts) as a fixed-width table of the given columns."""
    print("  ".join("%12s" % c[:12] for c in cols))
    for r in rows:
        print("  ".join(fmt % r[c] if isinstance(r[c], (int, float)) else "%12s" % r[c] for c in cols))
