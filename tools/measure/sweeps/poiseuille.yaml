# The Poiseuille channels of docs/validation.md ("Bingham Poiseuille", "Herschel-Bulkley
# Poiseuille") and the speed-for-accuracy table of docs/performance.md. One thread per run:
#   OMP_NUM_THREADS=1 build/cpu/tools/measure/sekiryu_measure --sweep tools/measure/sweeps/poiseuille.yaml \
#     [--only NAME,...] [--device cuda] --json poiseuille.json
runs:
  # Without renormalisation: harmonic (default) and arithmetic pair means, 10-80 cells (the
  # harmonic rows and the 80-cell arithmetic row were run on the H100: --device cuda).
  - name: bingham-harmonic
    case: channel
    cells: [10, 20, 40, 80]
    profile: true
  - name: bingham-arithmetic
    case: channel
    pair_mean: arithmetic
    cells: [10, 20, 40, 80]
  - name: bingham-geometric
    case: channel
    pair_mean: geometric
    cells: [20, 40]
  # Renormalised (viscosity.renormalise), the two means side by side; 80 cells to 3 s.
  - name: bingham-renormalised-arithmetic
    case: channel
    renormalise: true
    pair_mean: arithmetic
    cells: [10, 20, 40, 80]
    profile: true
  - name: bingham-renormalised-harmonic
    case: channel
    renormalise: true
    cells: [20, 40, 80]
    profile: true
  # Wall velocity (viscosity.wall_velocity): Newtonian and Bingham, DBC and extrapolated walls,
  # renormalisation off and on.
  - name: walls-newtonian-own
    case: channel
    law: newtonian
    cells: [10, 20, 40]
  - name: walls-newtonian-extrapolated
    case: channel
    law: newtonian
    walls: extrapolated
    cells: [10, 20, 40]
  - name: walls-bingham-own
    case: channel
    cells: [10, 20, 40]
  - name: walls-bingham-extrapolated
    case: channel
    walls: extrapolated
    cells: [10, 20, 40]
  - name: walls-newtonian-own-renormalised
    case: channel
    law: newtonian
    renormalise: true
    cells: [20, 40]
  - name: walls-newtonian-extrapolated-renormalised
    case: channel
    law: newtonian
    walls: extrapolated
    renormalise: true
    cells: [20, 40]
  - name: walls-bingham-own-renormalised
    case: channel
    renormalise: true
    cells: [20, 40]
  - name: walls-bingham-extrapolated-renormalised
    case: channel
    walls: extrapolated
    renormalise: true
    cells: [20, 40]
  # Herschel-Bulkley, n 0.5 (80 cells: H100).
  - name: herschel-bulkley
    case: channel
    law: herschel-bulkley
    cells: [10, 20, 40, 80]
    profile: true
  # Speed for accuracy (docs/performance.md): 20 cells over the viscosity cap, h/dp and the mean.
  - name: speed-mu-max
    case: channel
    cells: [20]
    mu_max: [50, 100, 200, 400]
  - name: speed-h-over-dp
    case: channel
    cells: [20]
    h_over_dp: [1.2]
  - name: speed-arithmetic
    case: channel
    cells: [20]
    pair_mean: arithmetic
