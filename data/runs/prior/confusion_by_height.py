# J5 on segnet4d (smac_infer predictions in /work/runs/look/pred_seg): range, height and remission of building, vegetation and truck points by true -> predicted raw class
import struct, array, math, sys
root='/work/shared/data/segnet4d'; pred='/work/runs/look/pred_seg/sequences/00/predictions'
VEG, BLD, TRUCK = 70, 50, 18   # raw ids
def hist(vals, edges):
    h=[0]*(len(edges)+1)
    for v in vals:
        k=0
        while k<len(edges) and v>=edges[k]: k+=1
        h[k]+=1
    n=max(1,len(vals)); return ' '.join('%.2f'%(x/n) for x in h)
groups={}
for f in ['000000','000001','000002','000003']:
    pts=array.array('f'); pts.frombytes(open(f'{root}/velodyne/{f}.bin','rb').read())
    gt=array.array('I'); gt.frombytes(open(f'{root}/labels/{f}.label','rb').read())
    pr=array.array('I'); pr.frombytes(open(f'{pred}/{f}.label','rb').read())
    for i in range(len(gt)):
        g=gt[i]&0xFFFF; p=pr[i]&0xFFFF
        if g not in (VEG,BLD,TRUCK): continue
        x,y,z,r=pts[4*i:4*i+4]
        key=(g,p)
        groups.setdefault(key,[]).append((math.hypot(x,y), z, r))
names={70:'veg',50:'bld',18:'truck',15:'?'}
for key in sorted(groups, key=lambda k:-len(groups[k])):
    v=groups[key]
    if len(v)<500: continue
    print(key, len(v))
    print('  range <5,10,15,20,30,40:', hist([a[0] for a in v],[5,10,15,20,30,40]))
    print('  z     <-1,0,1,2,3,5:    ', hist([a[1] for a in v],[-1,0,1,2,3,5]))
    print('  rem   <.05,.1,.2,.3,.5:  ', hist([a[2] for a in v],[.05,.1,.2,.3,.5]))
