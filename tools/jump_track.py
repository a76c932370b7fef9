# Track a channel run through its frames: every K-th frame, the particle
# count, the jump toe (first column from the inflow whose depth exceeds the
# mean of y1 and yt), the depth 1 m past the toe (or 0.3 m upstream of the
# outflow section, if nearer) and the kernel-sum over carried density in the
# tailwater interior (more than 2h from bed and surface, 0.3 m past the toe
# to 0.3 m before the outflow), divided by the lattice sum 1.00514 so that
# an undisturbed lattice reads 1.
# Usage: python3 tools/jump_track.py RUN_DIR [EVERY_SECONDS]  (pyarrow, numpy)
import sys, json, numpy as np, pyarrow.parquet as pq
run = sys.argv[1]; every = float(sys.argv[2]) if len(sys.argv) > 2 else 2.0
path = f'{run}/frames.parquet'
g = json.loads(pq.read_metadata(path).metadata[b'geometry'])['channel']
dx, h = g['spacing'], g['h']; y1, yt = g['y1'], g['yt']; xo = g['x_outflow']
xs, sh = g['step_x'], g['step_height']
t = pq.read_table(path, columns=['t', 'x', 'y', 'rho'])
T = t.column('t').to_numpy(); X = t.column('x').to_numpy(); Y = t.column('y').to_numpy(); R = t.column('rho').to_numpy()
def W(r):
    q = r / h; a = 7 / (4 * np.pi * h * h)
    return np.where(q < 2, a * (1 - q / 2) ** 4 * (2 * q + 1), 0)
def bed(x):
    return sh if (xs is not None and x < xs) else 0.0
print(f'{"t":>6} {"N":>6} {"toe":>6} {"depth/yt":>9} {"kernel/rho":>10} {"n":>5}')
times = np.unique(T); last = -1e9
for ti in times:
    if ti - last < every - 1e-9: continue
    last = ti
    m = T == ti; x, y, rho = X[m], Y[m], R[m]
    cols = np.arange(0.0, xo, dx)
    top = np.full(len(cols), np.nan)
    k = np.floor(x / dx).astype(int); ok = (k >= 0) & (k < len(cols))
    np.fmax.at(top, k[ok], y[ok])
    depth = top + 0.5 * dx - np.array([bed(c) for c in cols])
    wet = np.where(depth > 0.5 * (y1 + yt))[0]
    toe = cols[wet[0]] if len(wet) else np.nan
    xd = min(toe + 1.0, xo - 0.3) if np.isfinite(toe) else xo - 0.3
    dd = np.nanmean(depth[(cols > xd - 1.5 * dx) & (cols < xd + 1.5 * dx)])
    ci = np.clip(k, 0, len(cols) - 1)
    sel = (x > toe + 0.3) & (x < xo - 0.3) & (y > 2 * h) & (y < top[ci] - 2 * h)
    ratio = np.nan
    if sel.sum() > 5:
        d = np.hypot(x[sel, None] - x[None, :], y[sel, None] - y[None, :])
        mirror = np.hypot(x[sel, None] - x[None, :], y[sel, None] + y[None, :])  # bed images
        ks = 1000 * dx * dx * (W(d).sum(1) + W(mirror).sum(1))
        ratio = (ks / rho[sel]).mean() / 1.00514
    print(f'{ti:6.1f} {m.sum():6d} {toe:6.3f} {dd / yt:9.3f} {ratio:10.3f} {sel.sum():5d}')
