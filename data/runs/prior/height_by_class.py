# building / vegetation / trunk shares by height above the sensor at 12-30 m: the 7 real frames against the 20 simulated source scans (data/runs/prior/adapt_*.txt)
import array, math, glob, os, sys
def load(root_v, root_l, files):
    out={}
    for f in files:
        pts=array.array('f'); pts.frombytes(open(os.path.join(root_v,f+'.bin'),'rb').read())
        gt=array.array('I'); gt.frombytes(open(os.path.join(root_l,f+'.label'),'rb').read())
        for i in range(len(gt)):
            g=gt[i]&0xFFFF
            if g not in (50,70,71): continue
            x,y,z=pts[4*i:4*i+3]
            r=math.hypot(x,y)
            if not (12<=r<30): continue
            zb=int(math.floor(z+2))  # bins: z in [-2,-1)->0, [-1,0)->1, [0,1)->2, [1,2)->3
            out.setdefault(zb,{}).setdefault(g,0); out[zb][g]+=1
    return out
def show(name,d):
    print(name)
    for zb in sorted(d):
        if zb<0 or zb>3: continue
        t=sum(d[zb].values()); print('  z %+d..%+d: n %6d  building %.2f vegetation %.2f trunk %.2f'%(zb-2,zb-1,t,d[zb].get(50,0)/t,d[zb].get(70,0)/t,d[zb].get(71,0)/t))
R='/work/shared/data'
show('segnet4d', load(R+'/segnet4d/velodyne',R+'/segnet4d/labels',['000000','000001','000002','000003']))
s='/work/shared/data/semantickitti/sequences/00'
show('seq00', load(s+'/velodyne',s+'/labels',[os.path.basename(p)[:-4] for p in sorted(glob.glob(s+'/velodyne/*.bin'))]))
s='/work/runs/prior/sim_src/sequences/00'
show('sim (20)', load(s+'/velodyne',s+'/labels',[os.path.basename(p)[:-4] for p in sorted(glob.glob(s+'/velodyne/*.bin'))]))
