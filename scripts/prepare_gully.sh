#!/usr/bin/env bash
# Prepares the gully catchment (data/gully-catchment, docs/terrain.md) into a scene folder.
#   scripts/prepare_gully.sh OUT [DP] [T_END]
# DP defaults to 2 m (45 k particles, 375 of them the 3,000 m3 source: the resolution a user
# first tries on a 5 m DTM); 1 m gives 182 k (3,000 fluid), 0.5 m 742 k (24,000 fluid).
# SEKIRYU names the binary (default: build/cpu/apps/sekiryu/sekiryu).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/prepare_gully.sh OUT [DP] [T_END]}
dp=${2:-2.0}
t_end=${3:-60}
bin=${SEKIRYU:-build/cpu/apps/sekiryu/sekiryu}
d=data/gully-catchment
"$bin" prepare --dtm "$d/dtm.tif" --area "$d/area.geojson" --materials "$d/materials.yaml" \
  --source "$d/source.geojson" --dp "$dp" --zeta 10 --t-end "$t_end" --output-every 1 \
  --name gully-catchment --force --out "$out" >/dev/null
