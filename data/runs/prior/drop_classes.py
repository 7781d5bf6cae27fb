# Copies the 4 segnet4d frames without the points of some raw classes (points and labels removed).
import array, os, sys, glob
drop=set(int(x) for x in sys.argv[1].split(',')); out=sys.argv[2]
src='/work/shared/data/segnet4d'; dst=out+'/sequences/00'
os.makedirs(dst+'/velodyne', exist_ok=True); os.makedirs(dst+'/labels', exist_ok=True)
for p in sorted(glob.glob(src+'/velodyne/*.bin')):
    a=array.array('f'); a.frombytes(open(p,'rb').read())
    l=array.array('I'); l.frombytes(open(src+'/labels/'+os.path.basename(p)[:-4]+'.label','rb').read())
    A=array.array('f'); L=array.array('I')
    for i in range(len(l)):
        if (l[i]&0xFFFF) in drop: continue
        A.extend(a[4*i:4*i+4]); L.append(l[i])
    open(dst+'/velodyne/'+os.path.basename(p),'wb').write(A.tobytes())
    open(dst+'/labels/'+os.path.basename(p)[:-4]+'.label','wb').write(L.tobytes())
