#!/usr/bin/env python3
"""(yt - s) / y2 for the paper cases: the tailwater over the upper bed against
Belanger's conjugate depth of the inflow, y2 = y1 (sqrt(1 + 8 F1^2) - 1) / 2.

On a frictionless upper bed a jump can rest upstream of the drop only if
yt - s <= y2; above 1 it drifts to the inflow (session-4 note: T2 and T3 on
the free-slip bed). The ratio also sorts the paper's observed types.

Usage: python3 tools/conjugate_ratio.py [CASE ...]   (default T1..T7)
"""
import math
import sys
import tomllib

cases = sys.argv[1:] or [f"T{i}" for i in range(1, 8)]
for c in cases:
    path = f"cases/{c}.toml"
    text = open(path).read()
    scene = tomllib.loads(text)["scene"]
    y1, v1 = scene["inflow_depth"], scene["inflow_velocity"]
    yt, s = scene["tailwater_depth"], scene.get("step_height", 0.0)
    f1 = v1 / math.sqrt(9.81 * y1)
    y2 = 0.5 * y1 * (math.sqrt(1 + 8 * f1 * f1) - 1)
    observed = text.split("observed type:")[1].split("\n")[0].strip() if "observed type:" in text else "?"
    print(f"{c}: F1 {f1:.2f}  y2 {y2:.4f} m  yt - s {yt - s:.4f} m  (yt - s)/y2 {(yt - s) / y2:.3f}  observed {observed}")
