# Largest and mean speed over sqrt(g H) in every sixth frame of a still-tank run, and after 0.5 s
# (the `max speed` metric of make validate) the largest, where and when it is, and the largest
# 99th percentile of any frame.
# Usage: python3 tools/tank_speed.py RUN_DIR [H]  (H = water depth, 0.2 m by default; pyarrow, numpy)
import sys, numpy as np, pyarrow.parquet as pq
run = sys.argv[1]; depth = float(sys.argv[2]) if len(sys.argv) > 2 else 0.2
t = pq.read_table(f'{run}/frames.parquet', columns=['t', 'x', 'y', 'u', 'v'])
T = t.column('t').to_numpy(); X = t.column('x').to_numpy(); Y = t.column('y').to_numpy()
s = np.hypot(t.column('u').to_numpy(), t.column('v').to_numpy()) / np.sqrt(9.81 * depth)
for tt in np.unique(T)[::6]:
    m = T == tt
    print(f't {tt:5.2f} s  max {s[m].max():.4f}  mean {s[m].mean():.5f}')
late = np.where(T > 0.5)[0]
i = late[np.argmax(s[late])]
p99 = max(np.percentile(s[T == tt], 99) for tt in np.unique(T[late]))
print(f'largest after 0.5 s: {s[i]:.4f} at t = {T[i]:.2f} s, (x, y) = ({X[i]:.3f}, {Y[i]:.3f}) m; '
      f'largest 99th percentile of a frame: {p99:.4f}')
