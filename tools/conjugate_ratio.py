#!/usr/bin/env python3
"""Where each paper case sits between the momentum limits of a jump at an
abrupt drop (REFERENCES.md, "Jump at an abrupt drop: momentum limits").

Per case: F1, S = s/y1, Y = yt/y1; the tailwater Y of the minimum B-jump
(k = 1/2), the B-jump (k = 1) and the A-jump limit at the case's F1 and S;
the case's position in the band, (Y - Y_B) / (Y_A - Y_B) (0 at the B-jump
limit, 1 at the A-jump limit); and (yt - s) / y2, the tailwater over the
upper bed against Belanger's conjugate depth of the inflow.

Above the A-jump limit (position > 1, about where (yt - s)/y2 > 1) a jump
cannot rest at the drop: it moves up the upper bed. Bed friction does not
stop it: friction only takes momentum from the stream, so the inflow
section, where the stream has the most, is where the jump ends up (the
session-4 T2 and T3 runs on the free-slip bed: toes at 0.10 and 0.05 m).

Usage: python3 tools/conjugate_ratio.py [CASE ...]   (default T1..T7)
"""
import math
import sys
import tomllib


def bisect(f, a, b):
    fa = f(a)
    for _ in range(200):
        m = 0.5 * (a + b)
        fm = f(m)
        if (fm > 0) == (fa > 0):
            a, fa = m, fm
        else:
            b = m
    return 0.5 * (a + b)


def limits(f2, s):
    """Y of the minimum B-jump, the B-jump and the A-jump limit."""
    def b_limit(k):
        return bisect(lambda y: 2 * f2 * (1 - 1 / y) - (y * y - 1 - k * s * (2 + s)), 1.5, 12.0)
    a = bisect(lambda y: y * ((y - s) ** 2 - 1) / (2 * (y - 1)) - f2, max(1.5, s + 1.01), 12.0)
    return b_limit(0.5), b_limit(1.0), a


cases = sys.argv[1:] or [f"T{i}" for i in range(1, 8)]
print("case  F1    S     Y     Bmin  B     A     position  (yt-s)/y2  observed")
for c in cases:
    text = open(f"cases/{c}.toml").read()
    scene = tomllib.loads(text)["scene"]
    y1, v1 = scene["inflow_depth"], scene["inflow_velocity"]
    yt, s = scene["tailwater_depth"], scene.get("step_height", 0.0)
    f2 = v1 * v1 / (9.81 * y1)
    y2 = 0.5 * y1 * (math.sqrt(1 + 8 * f2) - 1)
    bmin, b, a = limits(f2, s / y1)
    y = yt / y1
    observed = text.split("observed type:")[1].split("\n")[0].strip() if "observed type:" in text else "?"
    print(f"{c:5} {math.sqrt(f2):.2f}  {s / y1:.2f}  {y:.2f}  {bmin:.2f}  {b:.2f}  {a:.2f}  "
          f"{(y - b) / (a - b):+.2f}     {(yt - s) / y2:.3f}      {observed}")
