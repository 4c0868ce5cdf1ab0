# Post-processing measurements (docs/performance.md, "Products"; docs/validation.md, wall forces).
#   build/cpu/tools/measure/sekiryu_measure --sweep tools/measure/sweeps/products.yaml [--only NAME] --json products.json
runs:
  - name: bench-150k
    case: bench-products
    particles: 150000
  - name: bench-10m
    case: bench-products
    particles: 1e7
  - name: wall-force
    case: hydrostatic-wall-force
    steps: 20000
