# Dry granular column collapse (2-D), aspect ratio a = H0 / L0 = 0.5, H0 = 0.1 m, 40 particle rows:
# the a = 0.5 column of GranularCollapse.MuIDepositExpectedMissAt20Rows at 40 rows (sekiryu_measure collapse --model mu-i --rows 40)
# (docs/validation.md). Elastoplastic Mohr-Coulomb phi 30 with the mu(I) rise Jop et al. (2006)
# measured on glass beads; the column stands against a wall at x = 0 and is released at t = 0.
# Deposit at t_end = 8 sqrt(H0/g): dL/L0 0.620 (published band 0.6-0.8), top undisturbed. 40 rows
# because coarser columns run short: dp 0.005 (20 rows) gives 0.534; dp 0.00125 (80 rows) 0.661.
name: granular-collapse-2d
dimension: 2
dp: 0.0025
time:
  end: 0.808          # 8 sqrt(H0 / g)
eos:
  c0: 19.81           # 20 sqrt(g H0)
viscosity:
  model: artificial   # damps the elastic waves; the material itself has no viscosity
  alpha: 0.1
  wall_velocity: extrapolated   # no-slip on the floor's surface (docs/rheology.md)
density_diffusion:
  model: fourtakas
walls:
  pressure: extrapolated        # DBC walls pump up under a sliding granular sheet
domain:
  min: [-0.01, 0, -0.01]
  max: [0.91, 0, 0.2]
output:
  every: 0.05
materials:
  - name: sand
    rho0: 1470                  # 0.6 of the grains' 2450
    rheology: elastoplastic
    yield: mohr_coulomb
    phi: 30
    phi_2: 41.86                # phi + (32.76 - 20.9), Jop et al.'s rise
    i0: 0.279
    grain_diameter: 0.0005
    grain_density: 2450
fluid:
  - min: [0.0025, 0, 0.0025]
    max: [0.2, 0, 0.1]
boundaries:
  - min: [-0.005, 0, -0.005]    # floor
    max: [0.9, 0, 0]
    fill: solid
  - min: [-0.005, 0, 0]         # wall behind the column
    max: [0, 0, 0.15]
    fill: solid
