"""Largest |v| / sqrt(g H) per frame of a still-water tank run (H = 0.2 m
unless given), and where it is.

usage: python3 tools/max_speed.py RUN_DIR [H]
e.g. ./target/release/sph-run cases/validation/hydrostatic.toml --out runs/hs \
       --set numerics.pressure_smoothing.enabled=false --set numerics.density_diffusion=0.1
"""
import sys

import numpy as np
import pyarrow.parquet as pq

run = sys.argv[1]
depth = float(sys.argv[2]) if len(sys.argv) > 2 else 0.2
t = pq.read_table(f"{run}/frames.parquet")
T, X, Y, U, V = (t.column(c).to_numpy() for c in ("t", "x", "y", "u", "v"))
s = np.hypot(U, V) / np.sqrt(9.81 * depth)
for tt in np.unique(T)[::6]:
    m = T == tt
    i = np.argmax(s[m])
    print(f"t={tt:.2f}  max={s[m][i]:.4f} at ({X[m][i]:.3f}, {Y[m][i]:.3f})  median={np.median(s[m]):.5f}")
