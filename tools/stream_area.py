# The supercritical stream on the upper bed, from its particles' area: over x bands of 0.1 m
# (0.1-0.4 m) and the frames from T0 on, the particles above the upper bed per frame, the
# depth they fill (count x spacing^2 / band length), their mean u, the discharge that depth
# and u give, the Froude number u / sqrt(g depth), their mean density and the 99th percentile
# of their height over the upper bed (the top of a rough surface). Unlike the top particle's
# height, the area depth does not grow when the surface roughens. (tools/stream_froude.py is
# the flat bed's: its depth is the surface's height over y = 0.)
# Usage: python3 tools/stream_area.py T0 RUN_DIR [RUN_DIR ...]  (pyarrow, numpy)
import sys
import json
import numpy as np
import pyarrow.parquet as pq

t0 = float(sys.argv[1])
for run in sys.argv[2:]:
    path = f'{run}/frames.parquet'
    g = json.loads(pq.read_metadata(path).metadata[b'geometry'])['channel']
    s, dx, xs = g['step_height'], g['spacing'], g['step_x']
    t = pq.read_table(path, columns=['t', 'x', 'y', 'u', 'rho'])
    T, X, Y, U, R = (t.column(c).to_numpy() for c in ('t', 'x', 'y', 'u', 'rho'))
    nf = len(np.unique(T[T >= t0]))
    if nf == 0:
        sys.exit(f'{path}: no frames from {t0} s')
    for a, b in ((0.1, 0.2), (0.2, 0.3), (0.3, 0.4)):
        if b > xs:  # the band must lie on the upper bed
            continue
        m = (T >= t0) & (X > a) & (X < b) & (Y > s)
        n = m.sum() / nf
        depth = n * dx * dx / (b - a)
        u = U[m].mean()
        print(f'{run} x {a}-{b} m: {n:.1f} particles/frame, area depth {depth * 1000:.1f} mm, '
              f'mean u {u:.3f} m/s, q {depth * u:.4f} m^2/s, F {u / np.sqrt(9.81 * depth):.2f}, rho {R[m].mean():.1f}, '
              f'top (99 %) {np.percentile(Y[m], 99) - s:.4f} m')
