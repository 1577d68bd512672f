#!/usr/bin/env python3
# Renders ASCII OFF files side by side into a PNG (needs Debian python3-matplotlib):
#   /usr/bin/python3 scripts/render_off.py out.png a.off b.off ...
import sys, numpy as np
import matplotlib; matplotlib.use("Agg")
import matplotlib.pyplot as plt
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
def read_off(p):
    L=[l for l in open(p) if l.strip() and not l.startswith('#')]
    nv,nf,_=map(int,L[1].split()[:3]); V=np.array([list(map(float,l.split()[:3])) for l in L[2:2+nv]])
    F=np.array([list(map(int,l.split()[1:4])) for l in L[2+nv:2+nv+nf]]); return V,F
fig=plt.figure(figsize=(12,4))
for i,p in enumerate(sys.argv[2:]):
    V,F=read_off(p); ax=fig.add_subplot(1,len(sys.argv)-2,i+1,projection='3d')
    tri=V[F]; n=np.cross(tri[:,1]-tri[:,0],tri[:,2]-tri[:,0]); n/=np.linalg.norm(n,axis=1)[:,None]+1e-30
    l=np.clip(n@np.array([0.3,-0.5,0.8])/np.linalg.norm([0.3,-0.5,0.8]),0,1)*0.8+0.2
    pc=Poly3DCollection(tri,facecolors=plt.cm.viridis(l),edgecolors='k',linewidths=0.1); ax.add_collection3d(pc)
    m=V.min(0); M=V.max(0); c=(m+M)/2; r=(M-m).max()/2
    ax.set_xlim(c[0]-r,c[0]+r); ax.set_ylim(c[1]-r,c[1]+r); ax.set_zlim(c[2]-r,c[2]+r); ax.set_title(p.split('/')[-1])
plt.savefig(sys.argv[1],dpi=80)
