# Granular column collapses against the published bands (docs/validation.md, "Granular column
# collapse" sections and "Corrected velocity gradient"); the CI tests run 20 rows. The 160-row
# runs are for the GPU (--device cuda).
#   OMP_NUM_THREADS=2 build/cpu/tools/measure/sekiryu_measure --sweep tools/measure/sweeps/collapse.yaml \
#     [--only NAME,...] [--device cuda] --json collapse.json
runs:
  # Mohr-Coulomb (held, erodible) column with deposition: the stopped deposit at 8 sqrt(H0/g).
  - name: stopped-deposit
    case: collapse
    model: mohr-coulomb
    deposit: true
    rows: [20, 40, 80, 160]
  # Elastoplastic, rate-independent phi 30.
  - name: elastoplastic
    case: collapse
    model: elastoplastic
    rows: [20, 40, 80, 160]
  - name: elastoplastic-shear-modulus
    case: collapse
    model: elastoplastic
    shear_modulus: 235000
  - name: elastoplastic-2g
    case: collapse
    model: elastoplastic
    shear_modulus: 942000
  - name: elastoplastic-alpha-0.05
    case: collapse
    model: elastoplastic
    alpha: 0.05
  - name: elastoplastic-alpha-0.2
    case: collapse
    model: elastoplastic
    alpha: 0.2
  # The rate-independent control of the mu(I) sweep: the same no-slip floor.
  - name: elastoplastic-no-slip
    case: collapse
    model: elastoplastic
    wall_velocity: extrapolated
    rows: [20, 40, 80, 160]
  # Elastoplastic with glass-bead mu(I) on a no-slip floor.
  - name: mu-i
    case: collapse
    model: mu-i
    rows: [20, 40, 80, 160]
  - name: mu-i-alpha-0.05
    case: collapse
    model: mu-i
    alpha: 0.05
  - name: mu-i-half-g
    case: collapse
    model: mu-i
    shear_modulus: 133000
  - name: mu-i-2g
    case: collapse
    model: mu-i
    shear_modulus: 532000
  - name: mu-i-dbc-floor
    case: collapse
    model: mu-i
    wall_velocity: own
  - name: mu-i-glass-beads
    case: collapse
    model: mu-i
    glass_beads: true
  # The corrected velocity gradient (velocity_gradient: corrected).
  - name: elastoplastic-corrected
    case: collapse
    model: elastoplastic
    velocity_gradient: corrected
    rows: [20, 40, 80]
  - name: mu-i-corrected
    case: collapse
    model: mu-i
    velocity_gradient: corrected
    rows: [20, 40, 80]
  # Erodible bed under a step collapse (GranularStepCollapse).
  - name: step-collapse
    case: step-collapse
    rows: [20, 40]
