# The roller beside the drop, after a 30 s spin-up: circulation (sum vort dx^2) over
# x = step .. step + 4 yt (negative: clockwise, the wave jump's bottom roller; positive:
# the surface roller of a B-jump), the mean u near the bed (y < 0.03 m) and in the top
# 3 cm there, and the profile of u at 0.05-0.25 m past the step.
# Usage: python3 tools/roller_sense.py RUN_DIR  (pyarrow, numpy)
import sys, json, numpy as np, pyarrow.parquet as pq
run=sys.argv[1]
path=f'{run}/frames.parquet'
g=json.loads(pq.read_metadata(path).metadata[b'geometry'])['channel']
xs, yt, dx = g['step_x'], g['yt'], g['spacing']
t=pq.read_table(path, columns=['t','x','y','u','vort'])
T=t.column('t').to_numpy(); sel=T>=30
X,Y,U,W=[t.column(c).to_numpy()[sel] for c in 'x y u vort'.split()]; T=T[sel]
nf=len(np.unique(T))
m=(X>xs)&(X<xs+4*yt)
print(f'{run}: circulation over x = step..step+4yt: {(W[m]*dx*dx).sum()/nf:+.3f} m^2/s; near-bed (y<0.03) u there {U[m&(Y<0.03)].mean():+.2f} m/s; surface (top 3 cm) u {U[m&(Y>yt-0.03)].mean():+.2f} m/s')
# vertical profile of u at x = step + 0.1 .. 0.2
for a,b in [(0.0,0.03),(0.03,0.06),(0.06,0.09),(0.09,0.12),(0.12,0.15),(0.15,0.2)]:
    mm=(X>xs+0.05)&(X<xs+0.25)&(Y>=a)&(Y<b)
    print(f'   y {a:.2f}-{b:.2f}: u {U[mm].mean():+.2f}')
