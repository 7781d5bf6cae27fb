# Second differences of range along a laser (three consecutive points of a KITTI .bin, same class, azimuth steps < 0.5 deg):
# |r0 - 2 r1 + r2| removes the planar trend; for i.i.d. range noise of std s its median is 1.65 s.
import array, math, glob, sys
CL={50:'building',70:'vegetation',40:'road',48:'sidewalk',10:'car',72:'terrain'}
def scan(binp, labp, acc):
    pts=array.array('f'); pts.frombytes(open(binp,'rb').read())
    gt=array.array('I'); gt.frombytes(open(labp,'rb').read())
    n=len(gt)
    P=[(pts[4*i],pts[4*i+1],pts[4*i+2]) for i in range(n)]
    for i in range(1,n-1):
        g=gt[i]&0xFFFF
        if g not in CL or (gt[i-1]&0xFFFF)!=g or (gt[i+1]&0xFFFF)!=g: continue
        a=[math.atan2(P[j][1],P[j][0]) for j in (i-1,i,i+1)]
        ok=True
        for j in range(2):
            d=abs(a[j]-a[j+1]); d=min(d,2*math.pi-d)
            if d>math.radians(0.5) or d<1e-5: ok=False
        if not ok: continue
        r=[math.sqrt(P[j][0]**2+P[j][1]**2+P[j][2]**2) for j in (i-1,i,i+1)]
        rb=min(int(r[1]//10),3)
        acc.setdefault((g,rb),[]).append(abs(r[0]-2*r[1]+r[2]))
def report(name, acc):
    print(name)
    for key in sorted(acc):
        v=sorted(acc[key]); n=len(v)
        if n<300: continue
        print('  %-10s %2d-%2d m: n %6d  median %.4f  (noise-equivalent std %.4f m)  q75 %.4f' % (CL[key[0]], key[1]*10, key[1]*10+10, n, v[n//2], v[n//2]/1.65, v[3*n//4]))
R='/work/shared/data'
acc={}
for f in ['000000','000001','000002','000003']: scan(f'{R}/segnet4d/velodyne/{f}.bin', f'{R}/segnet4d/labels/{f}.label', acc)
s=R+'/semantickitti/sequences/00'
for p in sorted(glob.glob(s+'/velodyne/*.bin')): scan(p, p.replace('velodyne','labels')[:-4]+'.label', acc)
report('real (7 labelled frames)', acc)
acc={}
s=sys.argv[1] if len(sys.argv)>1 else '/work/runs/prior/sim_src/sequences/00'
for p in sorted(glob.glob(s+'/velodyne/*.bin'))[:6]: scan(p, p.replace('velodyne','labels')[:-4]+'.label', acc)
report('simulated (6 scans of ' + s + ')', acc)
