"""Depth, mean velocity and Froude number of a supercritical stream on a flat bed at
x = 0.2, 0.35, 0.5 m (median over frames after 1.5 s; depth = top particle
+ half a spacing of 0.01 m).

usage: python3 tools/stream_froude.py RUN_DIR [RUN_DIR ...]
e.g. the bed-friction experiment of the session-3 note:
  ./target/release/sph-run cases/validation/uniform_channel.toml --out runs/st-ns \
    --set particles.spacing=0.01 --set time.end=3 --set numerics.renormalise=false \
    --set numerics.pressure_smoothing.enabled=false --set numerics.spray_threshold=0.15 \
    --set numerics.artificial_viscosity=0.02 --set scene.bed=no_slip
"""
import sys

import numpy as np
import pyarrow.parquet as pq

for run in sys.argv[1:]:
    t = pq.read_table(f"{run}/frames.parquet")
    T, X, Y, U = (t.column(c).to_numpy() for c in ("t", "x", "y", "u"))
    out = []
    for xc in [0.2, 0.35, 0.5]:
        m = (T > 1.5) & (abs(X - xc) < 0.02)
        d, q = [], []
        for tt in np.unique(T[m]):
            k = m & (T == tt)
            d.append(Y[k].max() + 0.005)
            q.append(U[k].mean())
        y, u = np.median(d), np.median(q)
        out.append(f"x={xc}: y={y:.4f} u={u:.3f} F={u / np.sqrt(9.81 * y):.2f}")
    print(run, " | ".join(out))
