#!/usr/bin/env bash
# Prepares the gully catchment (data/gully-catchment, docs/terrain.md) into a scene folder.
#   scripts/prepare_gully.sh OUT [DP] [T_END] [LAW]
# LAW: hbp (default; materials.yaml), hbp-implicit (the same with viscosity.implicit: true) or
# elastoplastic (materials-elastoplastic.yaml; `sekiryu prepare` then writes walls.pressure:
# extrapolated and raises the terrain layers for the steepest slope): docs/accuracy.md's cases.
# DP defaults to 2 m (45 k particles, 375 of them the 3,000 m3 source: the resolution a user
# first tries on a 5 m DTM); 1 m gives 182 k (3,000 fluid), 0.5 m 742 k (24,000 fluid).
# SEKIRYU names the binary (default: build/cpu/apps/sekiryu/sekiryu); LAYERS the terrain's boundary
# layers (prepare's --layers, default 3; prepare raises it for an elastoplastic material).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/prepare_gully.sh OUT [DP] [T_END]}
dp=${2:-2.0}
t_end=${3:-60}
law=${4:-hbp}
bin=${SEKIRYU:-build/cpu/apps/sekiryu/sekiryu}
d=data/gully-catchment
case $law in
  hbp | hbp-implicit) materials=$d/materials.yaml ;;
  elastoplastic) materials=$d/materials-elastoplastic.yaml ;;
  *) echo "scripts/prepare_gully.sh: LAW '$law': expected hbp, hbp-implicit or elastoplastic" >&2; exit 2 ;;
esac
"$bin" prepare --dtm "$d/dtm.tif" --area "$d/area.geojson" --materials "$materials" \
  --source "$d/source.geojson" --dp "$dp" --zeta 10 --t-end "$t_end" --output-every 1 --layers "${LAYERS:-3}" \
  --name gully-catchment --force --out "$out" >/dev/null
scene=$out/scene.yaml
edit() {  # one key of the written scene, which has every key once
  grep -q "^  $1: $2\$" "$scene" || { echo "scripts/prepare_gully.sh: $scene has no '  $1: $2'" >&2; exit 1; }
  sed -i "s/^  $1: $2\$/  $1: $3/" "$scene"
}
if [ "$law" = hbp-implicit ]; then edit implicit false true; fi
