# Density deficit D = (carried rho - kernel sum sum_j m_j W_ij) / rho0 of the
# particles of a channel run, followed by id through the frames: the window
# mean (0.8 < x < 1.7 m, more than a support above y = 0) per frame, then the
# same particles' mean D and x at earlier frames (where their deficit came
# from). Real particles only (no wall images), brute-force sums: for coarse
# runs (about 1000 particles).
# Usage: python3 tools/density_deficit.py RUN_DIR   (needs pyarrow, numpy)
import numpy as np, pyarrow.parquet as pq, json, sys
run=sys.argv[1]
t=pq.read_table(f'{run}/frames.parquet'); T=t.column('t').to_numpy()
g=json.loads(pq.read_metadata(f'{run}/frames.parquet').metadata[b'geometry']); dx=g['channel']['spacing']; h=1.5*dx
def W(r):
    q=r/h; a=7/(4*np.pi*h*h); return np.where(q<2,a*(1-q/2)**4*(2*q+1),0)
cols={c:t.column(c).to_numpy() for c in ['id','x','y','rho']}
m=1000*dx*dx
res={}
for tt in sorted(set(np.round(T,3))):
    s=np.abs(T-tt)<1e-6
    x,y,rho,ids=cols['x'][s],cols['y'][s],cols['rho'][s],cols['id'][s]
    d=np.hypot(x[:,None]-x[None,:],y[:,None]-y[None,:])
    S=m*W(d).sum(1)
    res[tt]=dict(zip(ids,zip(x,y,rho,S)))
times=sorted(res)
# interior particles at last time: y>2h above bed (bed at 0 for x>step) and x in 0.8..1.7
last=times[-1]
for tt in times[::2]:
    r=res[tt]; vals=[(v[0],v[1],(v[2]-v[3])/1000) for v in r.values() if 0.8<v[0]<1.7 and v[1]>2*h]
    D=np.array([v[2] for v in vals]); print(f't={tt} interior D mean {D.mean():+.3f} n={len(D)}')
# along paths: for particles interior at last time, D at earlier times
ids=[i for i,v in res[last].items() if 0.8<v[0]<1.7 and 2*h<v[1]]
for tt in times[::2]:
    D=[(res[tt][i][2]-res[tt][i][3])/1000 for i in ids if i in res[tt]]
    X=[res[tt][i][0] for i in ids if i in res[tt]]
    print(f'  same particles at t={tt}: n={len(D)} D mean {np.mean(D):+.3f}  x mean {np.mean(X):.2f}')
