# The mu(I) layer on a 25 degree incline against Bagnold (docs/validation.md, "Dense granular
# flow on an incline" and "Corrected velocity gradient"); the CI test runs 10 rows to 6 s.
#   OMP_NUM_THREADS=2 build/cpu/tools/measure/sekiryu_measure --sweep tools/measure/sweeps/bagnold.yaml \
#     [--only NAME,...] --json bagnold.json
runs:
  - name: resolution
    case: bagnold
    rows: [20, 40, 80]
    t_end: 7
  - name: profiles
    case: bagnold
    rows: [20, 40, 80]
    t_end: 7
    profile: true
  - name: alpha
    case: bagnold
    rows: [20]
    t_end: 7
    alpha: [0.01, 0.02, 0.04]
  - name: shear-modulus
    case: bagnold
    rows: [20]
    t_end: 7
    shear_modulus: [13300, 106400]
  - name: cfl-20
    case: bagnold
    rows: [20]
    t_end: 7
    cfl: 0.05
  - name: cfl-40
    case: bagnold
    rows: [40]
    t_end: 7
    cfl: 0.1
  - name: corrected-10
    case: bagnold
    rows: [10]
    velocity_gradient: corrected
  - name: corrected
    case: bagnold
    rows: [20, 40]
    t_end: 7
    velocity_gradient: corrected
  - name: wall-velocity-own
    case: bagnold
    rows: [10]
    t_end: 3
    wall_velocity: own
  - name: sliding
    case: sliding
    rows: [2, 4, 8, 16]
