#!/usr/bin/env bash
# Prepares the demo catchment (data/demo-catchment, docs/terrain.md) into a scene folder.
#   scripts/prepare_demo.sh OUT [DP] [T_END]
# DP defaults to 1.0 m (about 26 k particles: the whole run fits in 10 minutes on a 2-core CPU);
# 0.5 m gives about 8x the flow particles and 4x the terrain (about 120 k), 0.25 m about 0.8 M.
# SEKIRYU names the binary (default: build/cpu/apps/sekiryu/sekiryu).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/prepare_demo.sh OUT [DP] [T_END]}
dp=${2:-1.0}
t_end=${3:-20}
bin=${SEKIRYU:-build/cpu/apps/sekiryu/sekiryu}
d=data/demo-catchment
"$bin" prepare --dtm "$d/dtm.tif" --area "$d/area.geojson" --materials "$d/materials.yaml" \
  --source "$d/source.geojson" --erosion "$d/erosion.geojson" \
  --check-dam "$d/check_dam.geojson" --building "$d/buildings.geojson" \
  --dp "$dp" --zeta 10 --t-end "$t_end" --output-every 1 --name demo-catchment --force --out "$out" >/dev/null
