# Range noise from unlabelled scans: second differences of range along a laser (consecutive points, azimuth steps
# 0-0.5 deg), all points, by range; median / 1.65 = the std of i.i.d. noise on locally planar surfaces (an upper bound).
import array, math, glob, sys
def go(files):
    acc={}
    for f in files:
        pts=array.array('f'); pts.frombytes(open(f,'rb').read()); n=len(pts)//4
        A=[math.atan2(pts[4*i+1],pts[4*i]) for i in range(n)]
        Rr=[math.sqrt(pts[4*i]**2+pts[4*i+1]**2+pts[4*i+2]**2) for i in range(n)]
        for i in range(1,n-1):
            ok=True
            for j in (i-1,i):
                d=abs(A[j]-A[j+1]); d=min(d,2*math.pi-d)
                if d>math.radians(0.5) or d<1e-5: ok=False
            if not ok: continue
            rb=min(int(Rr[i]//5),5)
            acc.setdefault(rb,[]).append(abs(Rr[i-1]-2*Rr[i]+Rr[i+1]))
    for rb in sorted(acc):
        v=sorted(acc[rb]); m=v[len(v)//2]
        print('  %2d-%2d m: n %7d  median %.4f  noise-equivalent std %.4f' % (rb*5, rb*5+5, len(v), m, m/1.65))
for name in sys.argv[1:]:
    print(name); go(sorted(glob.glob(name+'/*.bin')) or sorted(glob.glob(name+'/sequences/00/velodyne/*.bin'))[:5])
