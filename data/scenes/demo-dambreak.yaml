# The default demo: a 3-D dam break against an obstacle (DualSPHysics' first example at a
# coarse spacing, with walls raised to 0.6 m so that splashes stay in the tank). It runs in a
# few minutes on a 2-core CPU; the terrain demo replaces it when libterrain lands.
name: demo-dambreak
dimension: 3
dp: 0.025
time:
  end: 1.0
kernel:
  type: wendland
eos:
  rho0: 1000
  c0: 34.3074   # 20 sqrt(g * 0.3)
viscosity:
  model: artificial
  alpha: 0.1
density_diffusion:
  model: fourtakas
  delta: 0.1
integrator:
  scheme: symplectic
  cfl: 0.2
output:
  every: 0.05
fluid:
  - min: [0, 0, 0]
    max: [0.4, 0.67, 0.3]
boundaries:
  - min: [0, 0, 0]
    max: [1.6, 0.67, 0.6]
    faces: [xmin, xmax, ymin, ymax, zmin]
  - min: [0.9, 0.24, 0]
    max: [1.02, 0.36, 0.45]
    faces: [xmin, xmax, ymin, ymax, zmax]
