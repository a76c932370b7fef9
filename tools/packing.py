# Packing ratio of a channel run: particles x spacing^2 over the area under
# the free surface for 1.2 < x < 1.8 m, at t = 1, 5, 10, 15, 20 s (1 = the
# particles fill the water as at the start; < 1 aerated/spread; > 1 packed).
# Usage: python3 tools/packing.py RUN [RUN...]  (folders under runs/; needs pyarrow, numpy)
import sys, pyarrow.parquet as pq, numpy as np
for run in sys.argv[1:]:
    t=pq.read_table(f'runs/{run}/frames.parquet')
    T=t.column('t').to_numpy(); y=t.column('y').to_numpy(); x=t.column('x').to_numpy(); rho=t.column('rho').to_numpy()
    import json
    md=pq.read_metadata(f'runs/{run}/frames.parquet').metadata
    g=json.loads(md[b'geometry']); dx=g['channel']['spacing']
    out=[]
    for ti in [1,5,10,15,20]:
        m=np.isclose(T,ti)
        if not m.any(): continue
        xm=x[m]; ym=y[m]
        area=0; n=0
        for a in np.arange(1.2,1.8,dx):
            c=(xm>=a)&(xm<a+dx)
            if c.any(): area += (ym[c].max()+dx/2)*dx; n+=c.sum()
        out.append(f"t={ti}: packing {n*dx*dx/area:.2f} depth~{area/0.6:.3f}")
    print(run, "; ".join(out))
