# The Louvain erosional dam break (docs/validation.md, "Louvain erosional dam break"):
# profiles at 0.25 .. 1.0 s (scripts/plot_louvain.py plots them).
#   build/cpu/tools/measure/sekiryu_measure --sweep tools/measure/sweeps/louvain.yaml [--only NAME] --json louvain.json
runs:
  - name: resolution
    case: louvain
    rows: [6, 12, 24]
  - name: kernel-width
    case: louvain
    rows: [6]
    h_over_dp: [1.1, 1.25, 1.414, 1.5]
