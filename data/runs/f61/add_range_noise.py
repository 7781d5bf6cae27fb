# Copies the 7 labelled real frames with Gaussian range noise of std S added along each ray (labels linked).
import array, math, os, random, sys, glob
S=float(sys.argv[1]); out=sys.argv[2]; random.seed(1)
for src,dst in [('/work/shared/data/semantickitti/sequences/00', out+'/kitti/sequences/00'), ('/work/shared/data/segnet4d', out+'/seg/sequences/00')]:
    os.makedirs(dst+'/velodyne', exist_ok=True); os.makedirs(dst+'/labels', exist_ok=True)
    for p in sorted(glob.glob(src+'/velodyne/*.bin')):
        a=array.array('f'); a.frombytes(open(p,'rb').read())
        for i in range(0,len(a),4):
            x,y,z=a[i],a[i+1],a[i+2]; r=math.sqrt(x*x+y*y+z*z)
            if r>0:
                k=(r+random.gauss(0,S))/r; a[i]=x*k; a[i+1]=y*k; a[i+2]=z*k
        open(dst+'/velodyne/'+os.path.basename(p),'wb').write(a.tobytes())
        l=src+'/labels/'+os.path.basename(p)[:-4]+'.label'
        t=dst+'/labels/'+os.path.basename(l)
        if not os.path.exists(t): os.symlink(l,t)
