# A Bingham mud dam break (tau_y 50 Pa, mu_p 1 Pa s), 468 k particles: the implicit viscous step's cost
# (docs/performance.md, "Rheology: implicit viscosity").
name: mud-dambreak-implicit
dimension: 3
dp: 0.006
time:
  end: 0.3
eos:
  rho0: 1800
  c0: 34.3074
viscosity:
  model: laminar
  implicit: true
integrator:
  scheme: symplectic
  cfl: 0.2
output:
  every: 0.1
materials:
  - name: mud
    rho0: 1800
    rheology: bingham
    mu: 1.0
    tau_y: 50
fluid:
  - min: [0, 0, 0]
    max: [0.4, 0.67, 0.3]
    material: mud
boundaries:
  - min: [0, 0, 0]
    max: [1.6, 0.67, 0.6]
    faces: [xmin, xmax, ymin, ymax, zmin]
