"""Counts the boundary edges (edges used by exactly one triangle) of a binary PLY written by isokit,
and checks that every edge is used at most twice with opposite directions (a consistently oriented
manifold). Prints the boundary count; exits 1 on a non-manifold or inconsistently oriented edge."""
import struct
import sys
from collections import Counter

data = open(sys.argv[1], "rb").read()
end = data.index(b"end_header\n") + len(b"end_header\n")
header = data[:end].decode()
nv = int(header.split("element vertex ")[1].split("\n")[0])
nf = int(header.split("element face ")[1].split("\n")[0])
at = end + 24 * nv
directed = Counter()
for t in range(nf):
    _, a, b, c = struct.unpack_from("<BIII", data, at + 13 * t)
    for u, v in ((a, b), (b, c), (c, a)):
        directed[(u, v)] += 1
bad = sum(1 for e, n in directed.items() if n > 1)
boundary = sum(1 for (u, v) in directed if (v, u) not in directed)
print(boundary)
if bad:
    print(f"{bad} directed edges used more than once", file=sys.stderr)
    sys.exit(1)
