# The tailgate's station (0.3 m upstream of the outflow section, 0.1 m window) per frame:
# surface depth, volume depth sum V / w, the pressure integral against g y^2 / 2 and
# sum u^2 V / w against q^2 / y (y the surface depth), and the momentum depth y_M, all
# over yt. Usage: python3 tools/station_momentum.py RUN_DIR [EVERY_SECONDS]  (pyarrow, numpy)
import sys, json, numpy as np, pyarrow.parquet as pq
run=sys.argv[1]; every=float(sys.argv[2]) if len(sys.argv)>2 else 2
path=f'{run}/frames.parquet'
g=json.loads(pq.read_metadata(path).metadata[b'geometry'])['channel']
dx=g['spacing']; xo=g['x_outflow']; yt=g['yt']; vt=g['vt']; q=vt*yt
xst=xo-0.3; x0,x1=xst-0.05,xst+0.05
t=pq.read_table(path, columns=['t','x','y','u','p','rho'])
T=t.column('t').to_numpy(); X=t.column('x').to_numpy()
sel=(X>x0)&(X<x1)
T,X,Y,U,P,R=[a[sel] for a in [T]+[t.column(c).to_numpy() for c in 'x y u p rho'.split()]]
last=-1e9
print(' t     surf/yt  Vdepth/yt  Sum(p)V/w / (g y^2/2)  Sum u^2 V/w / (q^2/y)  yM/yt')
for ti in np.unique(T):
    if ti-last<every-1e-9: continue
    last=ti; m=T==ti
    V=1000*dx*dx/R[m]
    # surface: mean over columns of top+dx/2
    cols=np.floor((X[m]-x0)/dx).astype(int); tops=[Y[m][cols==c].max()+dx/2 for c in np.unique(cols)]
    ys=np.mean(tops); vd=V.sum()/(x1-x0)
    Pp=(P[m]*V).sum()/(x1-x0)/1000; Uu=(U[m]**2*V).sum()/(x1-x0)
    M=Pp+Uu
    # momentum depth
    yy=np.linspace(0.08,0.3,20000); f=q*q/yy+9.81*yy*yy/2; yM=yy[np.argmin(abs(f-M))]
    print(f'{ti:5.1f}  {ys/yt:.3f}   {vd/yt:.3f}      {Pp/(9.81*ys*ys/2):.3f}                 {Uu/(q*q/ys):.3f}           {yM/yt:.3f}')
