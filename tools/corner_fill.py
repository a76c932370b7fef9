# The corner under the step's edge: particles per spacing^2 in x = step_x .. step_x + 3 dx,
# 0 < y < s, and their mean pressure against rho0 g (surface - y), the surface read 3 dx
# downstream of the face, over frames T0..T1 (a full corner reads about 1.0 and about 1x).
# Usage: python3 tools/corner_fill.py RUN_DIR T0 T1  (pyarrow, numpy)
import sys, json, numpy as np, pyarrow.parquet as pq
run=sys.argv[1]; t0=float(sys.argv[2]); t1=float(sys.argv[3])
path=f'{run}/frames.parquet'
g=json.loads(pq.read_metadata(path).metadata[b'geometry'])['channel']
xs, s, dx = g['step_x'], g['step_height'], g['spacing']
t=pq.read_table(path, columns=['t','x','y','p','rho'])
T=t.column('t').to_numpy(); sel=(T>=t0)&(T<=t1)
X,Y,P,R=[t.column(c).to_numpy()[sel] for c in 'x y p rho'.split()]; T=T[sel]
fr=np.unique(T); nf=len(fr)
w=3*dx
m=(X>xs)&(X<xs+w)&(Y>0)&(Y<s)
fill=m.sum()/nf/(w*s/dx/dx)
# local surface: highest particle in column xs+w..xs+w+dx per frame
tops=[]
for ti in fr:
    c=(T==ti)&(X>xs+w)&(X<xs+w+dx)
    if c.any(): tops.append(Y[c].max()+dx/2)
surf=np.mean(tops)
hyd=1000*9.81*(surf-Y[m])
print(f'{run} {t0}-{t1}s: corner fill {fill:.2f}, mean p {P[m].mean():.0f} Pa vs hydrostatic {hyd.mean():.0f} Pa (surface {surf:.3f} m), max rho {R[m].max()/1000 if m.any() else float("nan"):.3f}')
