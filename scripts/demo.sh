#!/usr/bin/env bash
# Installs what is missing, builds (with CUDA when nvcc is found), prepares the demo catchment
# (data/demo-catchment: DTM, source, erosion zone, check dam, two buildings), runs it and writes
# its products and images.   bash scripts/demo.sh [DP=1.0 m]   (0.5 raises the resolution ~8x)
set -euo pipefail
cd "$(dirname "$0")/.."
dp=${1:-1.0}
bash scripts/deps.sh
preset=cpu
if command -v nvcc >/dev/null 2>&1 || [ -x /usr/local/cuda/bin/nvcc ]; then preset=cuda; fi
cmake --preset "$preset" >/dev/null
cmake --build "build/$preset" --target sekiryu
bin="build/$preset/apps/sekiryu/sekiryu"
out=runs/demo-catchment
rm -rf "$out"
SEKIRYU="$bin" bash scripts/prepare_demo.sh "$out/scene" "$dp"
"$bin" run "$out/scene/scene.yaml" --out "$out" --device auto
"$bin" export "$out" -q
"$bin" render "$out" -q
"$bin" render "$out" --all --view oblique --colour speed --size 960x540 -q
echo
echo "Demo outputs in $(pwd)/$out:"
echo "  scene/                scene.yaml, particles.h5, summary.json (sekiryu prepare)"
echo "  snapshots/snap_*.h5   particle state per second (HDF5; see docs/fields.md)"
echo "  entrainment.csv       bed particles entrained over time"
echo "  vtk/particles.pvd     open in ParaView for the animation"
echo "  products/             deposit, max depth, speed, impact, arrival, erosion depth (GeoTIFF, EPSG:32632),"
echo "                        run-out extent (GeoPackage, GeoJSON), volumes, terrain.vtp"
echo "  images/               final map coloured by depth (PNG) and oblique_speed.mp4"
