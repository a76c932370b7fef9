# The load of the step face, frame window by frame window: the mean pressure of the
# particles within 1.5 spacings downstream of the face, in bands of one spacing over
# 0 < y < s (a band with no particle is dry: p = 0), integrated over the face's height,
# in units of the B-jump limit's load rho g s (2 y1 + s) / 2 (hydrostatic from the
# upstream surface y1 + s: k = 1 on the B-jump limit, REFERENCES.md). Beside it the
# circulation by the drop (as tools/roller_timeline.py: negative = the wave jump's
# bottom roller, positive = the B-jump's surface roller) and the surface right past the
# face (highest particle 3-4 spacings downstream, over the upper bed's y1 + s).
# Usage: python3 tools/face_load.py RUN_DIR [DT]  (pyarrow, numpy)
import sys, json, numpy as np, pyarrow.parquet as pq
run = sys.argv[1]; step = float(sys.argv[2]) if len(sys.argv) > 2 else 2.0
path = f'{run}/frames.parquet'
g = json.loads(pq.read_metadata(path).metadata[b'geometry'])['channel']
xs, s, dx, y1, yt = g['step_x'], g['step_height'], g['spacing'], g['y1'], g['yt']
t = pq.read_table(path, columns=['t', 'x', 'y', 'p', 'vort'])
T = t.column('t').to_numpy()
X, Y, P, W = (t.column(c).to_numpy() for c in ('x', 'y', 'p', 'vort'))
frames = np.unique(T)
b_load = 1000 * 9.81 * s * (2 * y1 + s) / 2
bands = np.arange(0.0, s + 1e-9, dx)
if bands[-1] < s - 1e-9:
    bands = np.append(bands, s)
print(f'{run}: B-limit face load {b_load:.2f} N/m; window {step} s')
for t0 in np.arange(frames.min(), frames.max() + 1e-9, step):
    fr = frames[(frames >= t0 - 1e-9) & (frames < t0 + step - 1e-9)]
    if len(fr) == 0:
        continue
    ks, circ, surf = [], [], []
    for tt in fr:
        m = T == tt
        face = m & (X > xs) & (X < xs + 1.5 * dx) & (Y > 0) & (Y < s)
        force = 0.0
        for lo, hi in zip(bands[:-1], bands[1:]):
            b = face & (Y >= lo) & (Y < hi)
            if b.any():
                force += P[b].mean() * (hi - lo)
        ks.append(force / b_load)
        r = m & (X > xs) & (X < xs + 4 * yt)
        circ.append((W[r] * dx * dx).sum())
        c = m & (X > xs + 3 * dx) & (X < xs + 4 * dx)
        surf.append(Y[c].max() + dx / 2 if c.any() else np.nan)
    print(f't {t0:6.1f}-{t0 + step:6.1f}  face load k {np.mean(ks):5.2f} (frames {np.min(ks):5.2f}..{np.max(ks):5.2f})'
          f'  circulation {np.mean(circ):+.3f} m^2/s  surface past the face {np.nanmean(surf) / (y1 + s):.2f} (y1 + s)')
