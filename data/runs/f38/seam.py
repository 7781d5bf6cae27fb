import numpy as np, sys
for f in sys.argv[1:]:
    p=np.fromfile(f,dtype=np.float32).reshape(-1,4)
    az=np.degrees(np.arctan2(p[:,1],p[:,0]))
    starts=[0]+[i+1 for i in range(len(az)-1) if az[i]<0 and az[i+1]>=0 and az[i+1]-az[i]<90]
    starts=np.array(starts); ends=np.r_[starts[1:],len(p)]
    print(f.split('/')[-1], 'runs',len(starts))
    r=np.hypot(p[:,0],p[:,1])
    for l in [50,56,60]:
        s,e=starts[l],ends[l]; a=az[s:e]; rr=r[s:e]
        front_start=np.median(rr[:15]); front_end=np.median(rr[-15:])
        w=np.where(np.diff(a)<-180)[0]
        if len(w):
            k=w[0]+1; rear_before=np.median(rr[max(0,k-15):k]); rear_after=np.median(rr[k:k+15])
        else: rear_before=rear_after=float('nan')
        print(f' laser {l}: front first {front_start:.2f} last {front_end:.2f} | rear before wrap {rear_before:.2f} after {rear_after:.2f}')
