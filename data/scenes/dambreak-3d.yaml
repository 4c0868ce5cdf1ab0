# DualSPHysics' first example (CaseDambreak) with its settings; `sekiryu bench` builds the
# same scene in code (libsim/src/host/cases.cpp) at any dp.
name: dambreak-3d
dimension: 3
dp: 0.0085
gravity: [0, 0, -9.81]
time:
  end: 1.5
kernel:
  type: cubic
  h_over_dp: 1.7320508
eos:
  rho0: 1000
  gamma: 7
  c0: 34.3074   # 20 sqrt(9.81 * 0.3)
viscosity:
  model: artificial
  alpha: 0.1
density_diffusion:
  model: fourtakas
  delta: 0.1
integrator:
  scheme: verlet
  verlet_ns: 40
  cfl: 0.2
domain:
  min: [-0.05, -0.05, -0.05]
  max: [1.65, 0.72, 1.2]
output:
  every: 0.05
fluid:
  - min: [0, 0, 0]
    max: [0.4, 0.67, 0.3]
boundaries:
  - min: [0, 0, 0]            # tank, open top
    max: [1.6, 0.6715, 0.4]   # far wall on the lattice plane past 0.67 m, as DualSPHysics draws it
    faces: [xmin, xmax, ymin, ymax, zmin]
  - min: [0.9, 0.24, 0]       # obstacle standing on the floor
    max: [1.02, 0.36, 0.45]
    faces: [xmin, xmax, ymin, ymax, zmax]
