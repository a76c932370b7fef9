# The separation bubble behind the drop of a channel run, time-averaged over frames
# T0..T1: along the lower bed in columns one spacing wide, the mean u of the particles
# within 1.5 spacings of the bed, the surface (highest particle + half a spacing) and
# the bed pressure's departure from the hydrostatic one under that surface, as a
# pressure coefficient Cp = (p_bed - rho0 g eta) / (rho0 U^2 / 2) with U = V1 (the
# stream arriving at the edge). The reattachment length x_R is where the near-bed u
# turns from upstream to downstream for good: the first column past the drop whose u is
# negative and stays positive for the next 3 spacings (a later eddy does not move it; the
# rule of `sph-run`'s `channel_metrics::reattachment_length`); printed in step heights s.
# Usage: python3 tools/reattachment.py RUN_DIR T0 T1  (pyarrow, numpy)
import sys, json, numpy as np, pyarrow.parquet as pq
run = sys.argv[1]; t0 = float(sys.argv[2]); t1 = float(sys.argv[3])
path = f'{run}/frames.parquet'
g = json.loads(pq.read_metadata(path).metadata[b'geometry'])['channel']
xs, s, dx, v1 = g['step_x'], g['step_height'], g['spacing'], g['v1']
t = pq.read_table(path, columns=['t', 'x', 'y', 'u', 'p'])
T = t.column('t').to_numpy(); sel = (T >= t0) & (T <= t1)
X, Y, U, P = (t.column(c).to_numpy()[sel] for c in ('x', 'y', 'u', 'p')); T = T[sel]
frames = np.unique(T)
edges = np.arange(xs, g['x_outflow'] - 0.2, dx)
centre = edges[:-1] + dx / 2
near = Y < 1.5 * dx
k = np.digitize(X, edges) - 1
ok = (k >= 0) & (k < len(centre))
n_near = np.bincount(k[ok & near], minlength=len(centre))
u_near = np.bincount(k[ok & near], U[ok & near], len(centre)) / np.maximum(n_near, 1)
p_near = np.bincount(k[ok & near], P[ok & near] + 1000 * 9.81 * Y[ok & near], len(centre)) / np.maximum(n_near, 1)
eta = np.zeros(len(centre))
for tt in frames:
    m = (T == tt) & ok
    top = np.full(len(centre), np.nan)
    np.fmax.at(top, k[m], Y[m])
    eta += np.nan_to_num(top + dx / 2)
eta /= len(frames)
cp = (p_near - 1000 * 9.81 * eta) / (0.5 * 1000 * v1 * v1)
xr = np.nan
for i in range(len(centre) - 3):
    if u_near[i] < 0 and np.all(u_near[i + 1:i + 4] > 0):
        xr = centre[i] + dx / 2 - xs
        break
print(f'{run} {t0}-{t1} s, {len(frames)} frames: reattachment x_R = {xr:.3f} m = {xr / s:.1f} s '
      f'(s = {s} m); min Cp {np.nanmin(cp[centre < xs + 12 * s]):+.3f} within 12 s of the face')
for i in range(0, len(centre), 2):
    if centre[i] > xs + 16 * s:
        break
    print(f'x - x_step {centre[i] - xs:6.3f} m ({(centre[i] - xs) / s:4.1f} s)  near-bed u {u_near[i]:+.3f} m/s'
          f'  surface {eta[i]:.3f} m  Cp {cp[i]:+.3f}')
