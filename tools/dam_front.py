# Dam-break front against Martin & Moyce and Koshizuka & Oka from the runs of make validate, with the
# front taken where the water is 1, 2 or 4 mm deep, and the release lag that fits the finest run.
# Usage: python3 tools/dam_front.py  (from the repository root; pyarrow, numpy)
import numpy as np, pyarrow.parquet as pq, sys
a=0.05715; g=9.81; sc=np.sqrt(2*g/a)
mm=np.loadtxt('data/martin_moyce_1952.csv',delimiter=',',comments='#',skiprows=3)
mm=mm[(mm[:,0]>=0.8)&(mm[:,0]<=2.6)]
for dx in ['0.005715','0.0028575','0.00142875']:
    t=pq.read_table(f'runs/validation/dam_break/dx{dx}/frames.parquet',columns=['t','x','y'])
    T=t.column('t').to_numpy();x=t.column('x').to_numpy();y=t.column('y').to_numpy()
    d=float(dx); out={}
    for thick in [1,2,4]:  # fixed physical thickness in mm
        ser=[]
        for tt in np.unique(T):
            m=T==tt; xs=x[m]; ys=y[m]
            # front: largest x such that water column there has top particle y > thick mm (binned by dx)
            bins=np.floor(xs/d).astype(int)
            top=np.full(bins.max()+1,-1.0); np.maximum.at(top,bins,ys)
            ok=np.where(top+0.5*d>thick*1e-3)[0]
            # contiguous from the column
            ser.append((tt*sc,(ok.max()+1)*d/a))
        ser=np.array(ser)
        z=np.interp(mm[:,0],ser[:,0],ser[:,1])
        out[thick]=np.mean((z-mm[:,1])/mm[:,1])
    print(dx, {k:round(v,4) for k,v in out.items()})
print('shift fit, finest, front = 1 particle-neighbour criterion & 4 mm')
dx='0.00142875'; d=float(dx)
t=pq.read_table(f'runs/validation/dam_break/dx{dx}/frames.parquet',columns=['t','x','y'])
T=t.column('t').to_numpy();x=t.column('x').to_numpy();y=t.column('y').to_numpy()
ser=[]
for tt in np.unique(T):
    m=T==tt; xs=x[m]; ys=y[m]; bins=np.floor(xs/d).astype(int)
    top=np.full(bins.max()+1,-1.0); np.maximum.at(top,bins,ys)
    ok=np.where(top+0.5*d>4e-3)[0]; ser.append((tt*sc,(ok.max()+1)*d/a))
ser=np.array(ser)
for s in [0,0.1,0.2,0.3,0.4]:
    z=np.interp(mm[:,0]-s,ser[:,0],ser[:,1]); e=(z-mm[:,1])/mm[:,1]
    print(s, np.round(e,3), round(np.mean(np.abs(e)),4))
ko=np.loadtxt('data/koshizuka_oka_1996.csv',delimiter=',',comments='#',skiprows=3)
z=np.interp(ko[:,0],ser[:,0],ser[:,1]); print('KO', np.round((z-ko[:,1])/ko[:,1],3))
