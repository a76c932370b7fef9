# Time-averaged momentum flux per unit width and mass density along a
# channel run, M(x) = <sum_col (u^2 + p / rho0) V> / w over columns of width
# w = 2 Sigma (V = m / rho, m = rho0 Sigma^2), with the mass flux
# q(x) = <sum_col u V> / w. In a steady frictionless channel both are
# constant along x, through the jump too (Belanger): a fall of M marks a
# force on the flow (bed, numerics), a rise the outflow's push.
# Usage: python3 tools/momentum_flux.py RUN_DIR [T_FROM [T_TO]]  (pyarrow, numpy)
import sys, json, numpy as np, pyarrow.parquet as pq
run = sys.argv[1]; t0 = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
t1 = float(sys.argv[3]) if len(sys.argv) > 3 else 1e9
path = f'{run}/frames.parquet'
g = json.loads(pq.read_metadata(path).metadata[b'geometry'])['channel']
dx = g['spacing']; xo = g['x_outflow']; y1, v1, yt, vt = g['y1'], g['v1'], g['yt'], g['vt']
t = pq.read_table(path, columns=['t', 'x', 'u', 'p', 'rho'])
T = t.column('t').to_numpy(); sel = (T >= t0) & (T <= t1)
X, U, P, R = [t.column(c).to_numpy()[sel] for c in ['x', 'u', 'p', 'rho']]
nf = len(np.unique(T[sel])); w = 2 * dx
V = 1000 * dx * dx / R
edges = np.arange(-0.1, xo + 0.3, w); k = np.digitize(X, edges) - 1
M = np.bincount(k, (U * U + P / 1000) * V, len(edges)) / (w * nf)
Q = np.bincount(k, U * V, len(edges)) / (w * nf)
print(f'{nf} frames, {t0}-{min(t1, T.max())} s; inflow M1 = {v1*v1*y1 + 9.81*y1*y1/2:.4f}, q1 = {v1*y1:.4f} m^2/s; Belanger tailwater M2 = {vt*vt*yt + 9.81*yt*yt/2:.4f}')
for i in range(0, len(edges) - 1, 3):
    print(f'x {edges[i] + dx:6.3f}  M {M[i]:.4f}  q {Q[i]:.4f}')
