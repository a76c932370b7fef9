# The water by the step's face, cell by cell: for spacing-square cells from the face (x =
# step_x ..) and the lower bed up (y = 0 ..), the mean number of particles a cell holds over
# frames T0..T1 (about 1 where the water is full, 0 where dry or void), their mean u [m/s] and
# their mean pressure [Pa].
# Shows where the corner under the stream leaving the edge is full, void or dry.
# Usage: python3 tools/corner_map.py RUN_DIR T0 T1 [NX NY]  (pyarrow, numpy)
import sys
import json
import numpy as np
import pyarrow.parquet as pq

run, t0, t1 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
nx = int(sys.argv[4]) if len(sys.argv) > 4 else 8
ny = int(sys.argv[5]) if len(sys.argv) > 5 else 10
path = f'{run}/frames.parquet'
g = json.loads(pq.read_metadata(path).metadata[b'geometry'])['channel']
xs, s, dx = g['step_x'], g['step_height'], g['spacing']
t = pq.read_table(path, columns=['t', 'x', 'y', 'u', 'p'])
T = t.column('t').to_numpy()
sel = (T >= t0) & (T <= t1)
X, Y, U, P = (t.column(c).to_numpy()[sel] for c in ('x', 'y', 'u', 'p'))
nf = len(np.unique(T[sel]))
if nf == 0:
    sys.exit(f'{path}: no frames in {t0}-{t1} s')
count = np.zeros((ny, nx))
usum = np.zeros((ny, nx))
psum = np.zeros((ny, nx))
ix = np.floor((X - xs) / dx).astype(int)
iy = np.floor(Y / dx).astype(int)
m = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
np.add.at(count, (iy[m], ix[m]), 1.0)
np.add.at(usum, (iy[m], ix[m]), U[m])
np.add.at(psum, (iy[m], ix[m]), P[m])
print(f'{run} {t0}-{t1} s ({nf} frames): step_x {xs} m, s {s} m, spacing {dx} m;'
      f' cells of one spacing, x from the face, y from the lower bed (the edge at y = s)')


def table(title, cell):
    print(title)
    for j in range(ny - 1, -1, -1):
        print(f'{j * dx:7.3f}  ' + ' '.join(cell(j, i) for i in range(nx)))


table('  y [m]  particles per cell', lambda j, i: f'{count[j, i] / nf:5.2f}')
table('  y [m]  mean u [m/s]',
      lambda j, i: f'{usum[j, i] / count[j, i]:5.2f}' if count[j, i] else '    -')
table('  y [m]  mean p [Pa]',
      lambda j, i: f'{psum[j, i] / count[j, i]:5.0f}' if count[j, i] else '    -')
