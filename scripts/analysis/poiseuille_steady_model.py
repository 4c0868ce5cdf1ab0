"""Discrete steady state of the SPH Morris viscous operator for plane Bingham Poiseuille flow.

A 1-D model of the channel in tests/validation/test_rheology.cpp: a perfect square lattice
(Wendland C2, 2-D), DBC wall rows (u = 0, the wall takes the fluid particle's viscosity), the
shear rate from the same uncorrected SPH velocity gradient, mu = min(mu_p + tau_y / gd, mu_max),
and the pair viscosity of the Morris term (harm: twice the harmonic mean, as libsim; arith:
mu_i + mu_j; geo: twice the geometric mean). Picard iterations on mu, direct solve for u.
It separates the spatial discretisation (no particle disorder, no time stepping) from the rest
of the SPH error. Usage: poiseuille_steady_model.py CELLS H_OVER_DP harm|arith|geo [MU_MAX]
"""
import math, sys
G=200; mup=2; ty=5; hw=0.05; rho=1000
N=int(sys.argv[1]); hf=float(sys.argv[2]); mode=sys.argv[3]; mumax=float(sys.argv[4]) if len(sys.argv)>4 else 100
dp=2*hw/N; h=hf*dp; y0=ty/G; V=dp*dp
def dw(r):
    q=r/h
    if q>=2: return 0
    return 7/(4*math.pi*h*h)*(-5*q)*(1-q/2)**3/h
n=int(2*h/dp)+2
Wl={}; Wg={}
for di in range(-n,n+1):
    for dk in range(-n,n+1):
        if di==0 and dk==0: continue
        r=math.hypot(di,dk)*dp
        if r>=2*h: continue
        fac=dw(r)/r
        Wl[dk]=Wl.get(dk,0)+V*fac          # Morris: sum V (mu_i+mu_j)/rho * fac * (u_i-u_j)
        Wg[dk]=Wg.get(dk,0)+V*(-dk*dp)*fac  # du/dz = sum V (u_j-u_i) gw_z
offs=sorted(Wl)
def uval(u,k): return 0.0 if (k<=0 or k>=N) else u[k]
def gdk(u,k): return abs(sum(Wg[d]*(uval(u,k+d)-uval(u,k)) for d in offs))
def solve(mu):
    # rows 1..N-1 unknown: sum_d Wl[d]*pv(mu_k,mu_j)/rho*(u_k-u_j) = -g  ->  A u = b
    M=N-1; A=[[0.0]*M for _ in range(M)]; b=[-(G/rho)]*M
    for k in range(1,N):
        for d in offs:
            j=k+d
            mj=mu[k] if (j<=0 or j>=N) else mu[j]
            pv=(4*mu[k]*mj/(mu[k]+mj) if mode=='harm' else (2*math.sqrt(mu[k]*mj) if mode=='geo' else mu[k]+mj))
            c=Wl[d]*pv/rho
            A[k-1][k-1]+=c
            if 0<j<N: A[k-1][j-1]-=c
    # Gaussian elimination
    for c in range(M):
        p=max(range(c,M),key=lambda r:abs(A[r][c])); A[c],A[p]=A[p],A[c]; b[c],b[p]=b[p],b[c]
        for r in range(c+1,M):
            f=A[r][c]/A[c][c]
            if f:
                for q in range(c,M): A[r][q]-=f*A[c][q]
                b[r]-=f*b[c]
    x=[0]*M
    for r in range(M-1,-1,-1):
        x[r]=(b[r]-sum(A[r][q]*x[q] for q in range(r+1,M)))/A[r][r]
    return [0]+x
mu=[mumax]*(N+1)
u=None
for it in range(300):
    u=solve(mu)
    new=[mumax]+[min(mup+ty/max(gdk(u,k),1e-12),mumax) for k in range(1,N)]
    mu=[0.7*a+0.3*b for a,b in zip(mu,new)]
plug_ex=G/(2*mup)*(hw-y0)**2
zc=hw
pl=[u[k] for k in range(1,N) if abs(k*dp-zc)<0.5*y0]
q=sum(u[1:])*dp
def uex(z):
    y=abs(z-hw)
    return G/(2*mup)*((hw-y0)**2-(max(y,y0)-y0)**2)
m=20000; qex=sum((0.5 if i in(0,m) else 1)*uex(2*hw*i/m) for i in range(m+1))*2*hw/m
print(f"N {N} h/dp {hf:.3f} {mode} mu_max {mumax}: plug {sum(pl)/len(pl)/plug_ex-1:+.4f} Q {q/qex-1:+.4f}")
