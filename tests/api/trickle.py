#!/usr/bin/env python3
"""trickle.py — slow-request client for tests/api/connections.sh (not a test itself).

Opens N connections to 127.0.0.1:PORT, each sending a request line and then one header byte
every STEP seconds (never finishing its headers), and records for each connection when the
server closed it, in seconds after its connect. Writes READY once every connection is open
and the results (JSON: {"opened": n, "refused": n, "cut_after_s": [...], "open_at_end": n})
to OUT once all are closed or BOUND seconds have passed. Bounded: at most BOUND seconds.

  trickle.py PORT N STEP BOUND READY OUT
"""
import json
import selectors
import socket
import sys
import time

port, n, step, bound = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
ready, out = sys.argv[5], sys.argv[6]

sel = selectors.DefaultSelector()
conns = {}  # socket -> connect time
refused = 0
for _ in range(n):
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.settimeout(2)
    try:
        s.connect(("127.0.0.1", port))
        s.sendall(b"GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ")
    except OSError:
        refused += 1
        s.close()
        continue
    s.setblocking(False)
    conns[s] = time.monotonic()
    sel.register(s, selectors.EVENT_READ)
opened = len(conns)
with open(ready, "w") as f:
    f.write(str(opened))

cut = []
t_end = time.monotonic() + bound
next_byte = time.monotonic() + step
while conns and time.monotonic() < t_end:
    for key, _ in sel.select(timeout=0.05):
        s = key.fileobj
        try:
            data = s.recv(4096)
        except OSError:
            data = b""
        if not data:  # closed by the server (EOF or reset)
            cut.append(time.monotonic() - conns.pop(s))
            sel.unregister(s)
            s.close()
    if time.monotonic() >= next_byte:
        next_byte += step
        for s in list(conns):
            try:
                s.send(b"a")
            except OSError:
                cut.append(time.monotonic() - conns.pop(s))
                sel.unregister(s)
                s.close()
with open(out, "w") as f:
    json.dump({"opened": opened, "refused": refused, "cut_after_s": cut,
               "open_at_end": len(conns)}, f)
