# Kernel-sum density over carried density for particles away from bed and
# surface (0.8 < x < 1.7 m), per frame: 1 when the density the continuity
# equation carries matches the particle arrangement.
# Usage: python3 tools/density_ratio.py RUN [RUN...]  (needs pyarrow, numpy)
import sys, json, numpy as np, pyarrow.parquet as pq
def W(r,h):
    q=r/h; a=7/(4*np.pi*h*h)
    return np.where(q<2, a*(1-q/2)**4*(2*q+1), 0)
for run in sys.argv[1:]:
    path=f'runs/{run}/frames.parquet'
    g=json.loads(pq.read_metadata(path).metadata[b'geometry']); dx=g['channel']['spacing']; h=1.5*dx; s=2*h
    t=pq.read_table(path); T=t.column('t').to_numpy(); X=t.column('x').to_numpy(); Y=t.column('y').to_numpy(); R=t.column('rho').to_numpy()
    out=[]
    for ti in np.unique(T)[::max(1,len(np.unique(T))//8)]:
        m=T==ti; x=X[m]; y=Y[m]; rho=R[m]
        top=np.array([y[abs(x-xi)<2*dx].max() for xi in x])
        sel=(x>0.8)&(x<1.7)&(y>s)&(y<top-1.5*s)
        if sel.sum()<20: continue
        d=np.hypot(x[sel,None]-x[None,:], y[sel,None]-y[None,:])
        rs=(1000*dx*dx*W(d,h)).sum(1)
        out.append(f"{ti:.1f}:{(rs/rho[sel]).mean():.3f}")
    print(run, " ".join(out))
