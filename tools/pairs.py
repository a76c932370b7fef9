# Particle pairing and tension per frame of a run: particles whose nearest neighbour is
# closer than 0.3 and 0.5 spacings (0.01 m runs; exact, from a cell grid), the fraction under tension (p < 0)
# and below -10 kPa, and the fraction more than 2 % off rho0.
# Usage: python3 tools/pairs.py RUN_DIR [EVERY_SECONDS]  (pyarrow, numpy)
import sys, numpy as np, pyarrow.parquet as pq
run=sys.argv[1]; every=float(sys.argv[2]) if len(sys.argv) > 2 else 5.0
t=pq.read_table(f'{run}/frames.parquet', columns=['t','x','y','rho','p'])
T=t.column('t').to_numpy(); X=t.column('x').to_numpy(); Y=t.column('y').to_numpy(); R=t.column('rho').to_numpy(); P=t.column('p').to_numpy()
last=-1e9
for ti in np.unique(T):
    if ti-last<every-1e-9: continue
    last=ti; m=T==ti; x=X[m]; y=Y[m]; r=R[m]; p=P[m]
    # grid-based nearest neighbour
    # nearest neighbour from a cell grid of 0.01 m cells
    cx=np.floor(x/0.01).astype(np.int64); cy=np.floor(y/0.01).astype(np.int64)
    nn=np.full(len(x),1.0)
    for dxc in (-1,0,1):
        for dyc in (-1,0,1):
            key=cx*100003+cy; key2=(cx+dxc)*100003+(cy+dyc)
            o=np.argsort(key); ks=key[o]
            lo=np.searchsorted(ks,key2,'left'); hi=np.searchsorted(ks,key2,'right')
            for k in range(int((hi-lo).max()) if len(x) else 0):
                j=np.where(lo+k<hi, o[np.minimum(lo+k,len(x)-1)], -1)
                ok=(j>=0)&(j!=np.arange(len(x)))
                d=np.where(ok, np.hypot(x-x[j], y-y[j]), 1.0)
                nn=np.minimum(nn,d)
    print(f't {ti:5.1f} N {len(x)} pairs<0.3dx {(nn<0.003).sum():4d} <0.5dx {(nn<0.005).sum():4d}  p<0: {(p<0).mean():.2f}  p<-10kPa {(p<-1e4).mean():.3f}  |rho-1000|>2%: {(abs(r-1000)>20).mean():.3f}')
