# A run's jump state in time blocks, from jump-probe's probes.parquet: per block the share of
# frames of each jump type (A, wave, B), and the block means of the toe position, the
# circulation of the roller by the drop and the drop face's load factor k.
# Run jump-probe with --spin-up 0 to see the whole run (the study's files leave out 30 s).
# Usage: python3 tools/blocks.py PROBES.parquet [BLOCK_S]  (pyarrow, numpy)
import sys
import numpy as np
import pyarrow.parquet as pq

path = sys.argv[1]
block = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
t = pq.read_table(path, columns=['signal', 't', 'value']).to_pydict()
sig, T, V = np.array(t['signal']), np.array(t['t']), np.array(t['value'])


def series(name):
    m = sig == name
    return T[m], V[m]


tj, kind = series('jump_type')
if tj.size == 0:
    sys.exit(f"{path}: no 'jump_type' signal")
others = {name: series(name) for name in ('toe_x', 'circulation', 'face_load')}
print(f"{'block [s]':>12} {'frames':>6} {'A %':>5} {'wave %':>6} {'B %':>5}"
      f" {'toe [m]':>8} {'circ [m^2/s]':>12} {'k':>6}")
start = np.floor(tj.min() / block) * block
while start <= tj.max():
    m = (tj >= start) & (tj < start + block)
    if m.any():
        shares = [100.0 * np.mean(kind[m] == c) for c in (0, 1, 2)]
        means = []
        for name in ('toe_x', 'circulation', 'face_load'):
            ts, vs = others[name]
            w = (ts >= start) & (ts < start + block) & np.isfinite(vs)
            means.append(vs[w].mean() if w.any() else np.nan)
        print(f"{start:5.0f}-{start + block:<6.0f} {m.sum():6d} {shares[0]:5.0f} {shares[1]:6.0f}"
              f" {shares[2]:5.0f} {means[0]:8.3f} {means[1]:+12.3f} {means[2]:6.2f}")
    start += block
