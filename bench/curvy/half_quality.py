#!/usr/bin/env python3
"""Rewrites the `quality` of a binary PLY written by `curvy saliency` (x y z
quality floats, then faces) to Q = 1 on one side of a plane through the
model's centre and Q = 0 on the other: the paper's mushroom experiment
(Sec. 4.2). Usage: half_quality.py IN.ply OUT.ply [AXIS]   (AXIS: x, y or z; default x)"""
import struct
import sys


def main():
    src, dst = sys.argv[1], sys.argv[2]
    axis = "xyz".index(sys.argv[3] if len(sys.argv) > 3 else "x")
    data = open(src, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode()
    n = int(next(l.split()[2] for l in header.splitlines() if l.startswith("element vertex")))
    verts = [struct.unpack_from("<4f", data, end + 16 * i) for i in range(n)]
    lo = min(v[axis] for v in verts)
    hi = max(v[axis] for v in verts)
    mid = 0.5 * (lo + hi)
    out = bytearray(data[:end])
    for v in verts:
        out += struct.pack("<4f", v[0], v[1], v[2], 1.0 if v[axis] < mid else 0.0)
    out += data[end + 16 * n:]
    open(dst, "wb").write(out)


if __name__ == "__main__":
    main()
