# Quick look: particles coloured by a column (default vort, +-30 1/s).
# Usage: python3 tools/snapshots.py FRAMES.parquet 6,9,12 OUT.png [column]  (needs matplotlib)
import sys, pyarrow.parquet as pq, numpy as np
import matplotlib; matplotlib.use('Agg'); import matplotlib.pyplot as plt
path, times, out = sys.argv[1], [float(t) for t in sys.argv[2].split(',')], sys.argv[3]
field = sys.argv[4] if len(sys.argv) > 4 else 'vort'
t = pq.read_table(path).to_pandas() if False else pq.read_table(path)
T = t.column('t').to_numpy()
fig, axs = plt.subplots(len(times), 1, figsize=(14, 2.2*len(times)))
axs = np.atleast_1d(axs)
for ax, tt in zip(axs, times):
    ts = np.unique(T); tk = ts[np.argmin(abs(ts-tt))]
    m = T == tk
    x = t.column('x').to_numpy()[m]; y = t.column('y').to_numpy()[m]; c = t.column(field).to_numpy()[m]
    lim = 30 if field == 'vort' else None
    sc = ax.scatter(x, y, c=c, s=3, cmap='RdBu_r' if field=='vort' else 'viridis', vmin=-lim if lim else None, vmax=lim)
    ax.plot([-0.1,0.5,0.5,2.0],[0.032,0.032,0,0],'k-')
    ax.set_aspect('equal'); ax.set_xlim(-0.1, 2.05); ax.set_ylim(-0.01, 0.3); ax.set_title(f't={tk:.2f} s, n={m.sum()}')
    plt.colorbar(sc, ax=ax)
plt.tight_layout(); plt.savefig(out, dpi=70)
