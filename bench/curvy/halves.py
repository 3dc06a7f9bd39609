#!/usr/bin/env python3
"""Support material on each side of a vertical plane, from a G-code file (ours,
PrusaSlicer's or Cura's): the paper's mushroom experiment (Sec. 4.2), where one
half of the model has Q = 1 and the other Q = 0. The plane is x = the middle of
the object's extrusions (or --x X). Prints the support extrusion length (mm)
and filament (mm) per side, and their ratio.

Usage: halves.py G.gcode [--x X]"""
import re
import sys


def main():
    path = sys.argv[1]
    x_cut = float(sys.argv[sys.argv.index("--x") + 1]) if "--x" in sys.argv else None
    absE, e, t = True, 0.0, ""
    x = y = 0.0
    moves = []  # (x0, y0, x1, y1, de, is_support)
    for line in open(path, errors="replace"):
        if line.startswith(";TYPE:"):
            t = line[6:].strip().lower()
            continue
        c = line.split(";")[0]
        if c.startswith("M83"):
            absE = False
        elif c.startswith("M82"):
            absE = True
        elif c.startswith("G92"):
            m = re.search(r"E(-?[\d.]+)", c)
            e = float(m.group(1)) if m else e
        elif c.startswith(("G1", "G0")):
            mx = re.search(r"X(-?[\d.]+)", c)
            my = re.search(r"Y(-?[\d.]+)", c)
            me = re.search(r"E(-?[\d.]+)", c)
            nx = float(mx.group(1)) if mx else x
            ny = float(my.group(1)) if my else y
            de = 0.0
            if me:
                v = float(me.group(1))
                de = v - e if absE else v
                e = v if absE else e + v
            if de > 0 and (mx or my):
                moves.append((x, y, nx, ny, de, "support" in t))
            x, y = nx, ny
    if x_cut is None:
        xs = [m[0] for m in moves if not m[5]] + [m[2] for m in moves if not m[5]]
        x_cut = 0.5 * (min(xs) + max(xs))
    side = {"low_x": [0.0, 0.0], "high_x": [0.0, 0.0]}
    for x0, y0, x1, y1, de, sup in moves:
        if not sup:
            continue
        k = "low_x" if 0.5 * (x0 + x1) < x_cut else "high_x"
        side[k][0] += ((x1 - x0) ** 2 + (y1 - y0) ** 2) ** 0.5
        side[k][1] += de
    lo, hi = side["low_x"], side["high_x"]
    print(f"cut x = {x_cut:.2f} mm")
    print(f"support on x < cut: {lo[0]:.0f} mm extruded, {lo[1]:.0f} mm filament")
    print(f"support on x > cut: {hi[0]:.0f} mm extruded, {hi[1]:.0f} mm filament")
    if lo[1] > 0:
        print(f"x > cut / x < cut filament: {hi[1] / lo[1]:.2f} ({100 * (1 - hi[1] / lo[1]):.0f}% less)")


if __name__ == "__main__":
    main()
