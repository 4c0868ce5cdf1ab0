#!/usr/bin/env bash
# Installs what is missing, builds (with CUDA when nvcc is found) and runs the demo scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
preset=cpu
if command -v nvcc >/dev/null 2>&1 || [ -x /usr/local/cuda/bin/nvcc ]; then preset=cuda; fi
cmake --preset "$preset" >/dev/null
cmake --build "build/$preset" --target sekiryu
out=runs/demo-dambreak
bin="build/$preset/apps/sekiryu/sekiryu"
"$bin" run data/scenes/demo-dambreak.yaml --out "$out" --device auto
"$bin" export "$out" -q
echo
echo "Demo outputs in $(pwd)/$out:"
echo "  snapshots/snap_*.h5   particle state per 0.05 s (HDF5; see docs/fields.md)"
echo "  vtk/particles.pvd     open in ParaView for the animation"
echo "  products/             deposit, max depth, speed, impact, arrival (GeoTIFF) and run-out extent (GeoPackage, GeoJSON)"
