# The horizontal force the lower bed's mirror images exert on the fluid, per x bin, time-averaged.
# On a free-slip flat bed the horizontal momentum flux M(x) (tools/momentum_flux.py) should be
# constant along x, and a fall of M behind the drop would be a force on the flow. This sums the
# pressure term of sph-core's momentum equation over the pairs (real particle i, image of real
# particle j mirrored in the lower bed), the images built as sph-core's images.rs builds them:
# position (x_j, -y_j), pressure p_j + rho0 g (y_j - y_image) clamped at p0 = 0, density from the
# linear EOS, mass m_j / rho_j * rho_image (Wendland C2, support 2h), twice:
# - "images": as the solver has them;
# - "mirror": the image pressure p_j without the hydrostatic term (density and mass the source's).
#   Then (i, image j) and (j, image i) are equal and opposite, so the mirror column is pressure
#   passed along the bed through the images between bins (the near-bed share of the section's
#   pressure force, which M's column sum already counts), not a force on the fluid as a whole.
# "images - mirror" is what does not cancel pairwise: the bed's net horizontal force on the fluid
# (from the hydrostatic term with an anisotropic near-bed arrangement, and the clamp). The
# viscous terms (free slip: the image's u is the source's) cancel pairwise and are left out. The
# last bin, next to the outflow buffer (absent from the frames), is one-sided and not a measure.
# Units: force per unit width over rho0 [m^3/s^2], those of M.
# Usage: python3 tools/bed_image_force.py RUN_DIR [T_FROM [T_TO [BIN_M]]]  (pyarrow, numpy, scipy)
import sys, json, numpy as np, pyarrow.parquet as pq
from scipy.spatial import cKDTree

run = sys.argv[1]
t0 = float(sys.argv[2]) if len(sys.argv) > 2 else 30.0
t1 = float(sys.argv[3]) if len(sys.argv) > 3 else 1e9
bin_w = float(sys.argv[4]) if len(sys.argv) > 4 else 0.06
path = f'{run}/frames.parquet'
g = json.loads(pq.read_metadata(path).metadata[b'geometry'])['channel']
dx, h, xs, bed = g['spacing'], g['h'], g['step_x'], g['bed_lower']
rho0, c0, grav = 1000.0, 30.0, 9.81
mass = rho0 * dx * dx
alpha = 7.0 / (4.0 * np.pi * h * h)
t = pq.read_table(path, columns=['t', 'x', 'y', 'p', 'rho'])
T = t.column('t').to_numpy()
sel = (T >= t0) & (T <= t1)
T, X, Y, P, R = T[sel], *[t.column(c).to_numpy()[sel] for c in ['x', 'y', 'p', 'rho']]
frames = np.unique(T)
edges = np.arange(xs, g['x_outflow'] + bin_w, bin_w)
total = {'images': np.zeros(len(edges) - 1), 'mirror': np.zeros(len(edges) - 1)}
for f in frames:
    m = T == f
    x, y, p, r = X[m], Y[m] - bed, P[m], R[m]
    near = (x > xs) & (y < 2.0 * h)
    x, y, p, r = x[near], y[near], p[near], r[near]
    # Images of the near-bed particles past the step's face in the lower bed (the corner's point
    # images and the face's mirror images belong to other walls).
    pg = np.maximum(p + rho0 * grav * 2.0 * y, 0.0)
    rg = rho0 + pg / (c0 * c0)
    variants = {'images': (pg, rg, mass / r * rg), 'mirror': (p, r, np.full(len(p), mass))}
    pairs = cKDTree(np.c_[x, y]).query_ball_tree(cKDTree(np.c_[x, -y]), 2.0 * h)
    fx = {k: np.zeros(len(x)) for k in variants}
    for i, js in enumerate(pairs):
        if not js:
            continue
        js = np.asarray(js)
        ddx, ddy = x[i] - x[js], y[i] + y[js]
        rr = np.hypot(ddx, ddy)
        q = rr / h
        ok = (q > 1e-12) & (q < 2.0)
        dwdr = alpha * (-5.0 * q * (1.0 - 0.5 * q) ** 3) / h
        fac = np.where(ok, dwdr / np.where(ok, rr, 1.0), 0.0) * ddx
        for k, (pv, rv, mv) in variants.items():
            coef = p[i] / r[i] ** 2 + pv[js] / rv[js] ** 2
            fx[k][i] = -np.sum(mv[js] * coef * fac) * mass
    b = np.digitize(x, edges) - 1
    ok = (b >= 0) & (b < len(edges) - 1)
    for k in variants:
        total[k] += np.bincount(b[ok], fx[k][ok], len(edges) - 1)
mean = {k: v / len(frames) / rho0 for k, v in total.items()}
print(f'{len(frames)} frames, {t0}-{min(t1, frames.max())} s: x-force of the lower bed\'s images on the fluid / rho0 [m^3/s^2]')
print(f'{"x [m]":>13} {"images":>9} {"mirror":>9} {"images - mirror":>16} {"its sum from the drop":>22}')
net = 0.0
for a, b, vi, vm in zip(edges[:-1], edges[1:], mean['images'], mean['mirror']):
    net += vi - vm
    print(f'{a:6.3f}-{b:6.3f} {vi:+9.5f} {vm:+9.5f} {vi - vm:+16.5f} {net:+22.5f}')
