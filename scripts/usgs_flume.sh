#!/usr/bin/env bash
# The USGS flume series (Iverson et al. 2011; docs/validation.md "USGS flume"): the bare bed and the
# five bed water contents for each pore-pressure form, their front speed, volume growth, gain, runout
# and gauges, and the table docs/validation/usgs_flume.md with its plot.
#
#   bash scripts/usgs_flume.sh prepare DP DIR [ROWS]   scenes into DIR/dp<DP>/<row>/ (needs the GDAL build)
#   bash scripts/usgs_flume.sh run DIR [JOBS] [ROWS]   runs every prepared scene under DIR not yet run,
#                                                      JOBS at a time (default 1), then measures it
#   bash scripts/usgs_flume.sh collect DIR DEST         the measured files (no snapshots) into DEST
#   bash scripts/usgs_flume.sh table DIR...            docs/validation/usgs_flume.md and its SVG
#   bash scripts/usgs_flume.sh all DP [JOBS]           prepare, run and table in runs/usgs-flume
#
# Rows: `bare` (tests I and J), `bare-saturated` (the source's yield on 3.16's p' instead), `<form>-<wc>` for form thesis | storage and wc 0.148 0.183 0.220
# 0.253 0.280 (tests H G F C A), and `off-0.220`: the bed without a transported pore pressure (its
# yield reads p' = p, the same at every water content). ROWS: a space-separated subset (all by
# default). Environment: SEKIRYU, SEKIRYU_MEASURE (binaries), DEVICE (auto), T_END (16 s),
# RUN_TIMEOUT (seconds per run, none by default: a run stopped early is measured on the snapshots
# it wrote), PYTHON (python3, with matplotlib, for `table`).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
SEKIRYU=${SEKIRYU:-$root/build/dev/apps/sekiryu/sekiryu}
SEKIRYU_MEASURE=${SEKIRYU_MEASURE:-$root/build/dev/tools/measure/sekiryu_measure}
DEVICE=${DEVICE:-auto}
T_END=${T_END:-16}
water_contents="0.148 0.183 0.220 0.253 0.280"
all_rows() {
  echo bare bare-saturated
  for f in thesis storage; do for w in $water_contents; do echo "$f-$w"; done; done
  echo off-0.220
}

prepare() {
  local dp=$1 dir=$2; shift 2
  local rows=${*:-$(all_rows)} out="$dir/dp$dp" mats=data/materials/usgs-flume-pore.yaml
  mkdir -p "$out"
  for row in $rows; do
    local form=${row%-*} wc=${row#*-} extra=()
    [[ "$row" == bare* ]] && extra=(--no-bed)
    "$SEKIRYU" prepare --usgs-flume --dp "$dp" --materials "$mats" --out "$out/$row" --t-end "$T_END" \
      --output-every 0.1 --force "${extra[@]}" >/dev/null
    if [ "$row" != bare ]; then
      # The bed is the second material: its water content and pore-pressure form; or the source
      # on the saturated estimate (3.16) for bare-saturated.
      python3 - "$out/$row/scene.yaml" "$form" "$wc" <<'EOF'
import re, sys
path, form, wc = sys.argv[1:]
text = open(path).read()
if wc == "saturated":
    text, n = re.subn(r"(\n    saturated: )false", r"\g<1>true", text, count=1)
    if n != 1:
        sys.exit(f"{path}: no source `saturated` key")
    open(path, "w").write(text)
    sys.exit(0)
head, sep, bed = text.partition("  - name: 'bed'")
if not sep:
    sys.exit(f"{path}: no bed material")
bed = re.sub(r"(\n    water_content: )[^\n]*", r"\g<1>" + wc, bed, count=1)
bed = re.sub(r"(\n    pore_pressure: )[^\n]*", r"\g<1>" + form, bed, count=1)
if form == "off":  # no material transports p_w: no pore_water section either
    head = re.sub(r"\npore_water:[^\n]*(\n  [^\n]*)*", "", head, count=1)
    bed = re.sub(r"\n    (pore_pressure_start|hydraulic_conductivity|permeability|pore_fluid_viscosity|water_bulk_modulus"
                 r"|air_bulk_modulus): [^\n]*", "", bed)
open(path, "w").write(head + sep + bed)
EOF
    fi
    echo "prepared $out/$row"
  done
}

run_one() {
  local scene=$1 row dir
  dir=$(dirname "$scene")
  row=$(basename "$dir")
  local t0=$SECONDS
  rm -rf "$dir/run"  # a row not measured yet is run again from the start
  local limit=()
  [ -n "${RUN_TIMEOUT:-}" ] && limit=(timeout "$RUN_TIMEOUT")
  if "${limit[@]}" "$SEKIRYU" run "$scene" --device "$DEVICE" --no-vtk --out "$dir/run" >"$dir/run.log" 2>&1; then :; else
    echo "$row: the run failed (rc $?), $dir/run.log:"; tail -3 "$dir/run.log"; fi
  echo "$((SECONDS - t0))" >"$dir/wall_s"
  "$SEKIRYU_MEASURE" flume --run "$dir/run" --label "$row" --json "$dir/flume.json" >"$dir/flume.log" 2>&1 || tail -2 "$dir/flume.log"
  "$SEKIRYU" gauges "$dir/run" --out "$dir/gauges" >"$dir/gauges.log" 2>&1 || tail -2 "$dir/gauges.log"
  echo "$row: $(tail -1 "$dir/run.log" | cut -c1-120)"
}

run_all() {
  local dir=$1 jobs=${2:-1}; shift 2 || shift $#
  local want=${*:-}
  local scenes=()
  while IFS= read -r s; do
    local row
    row=$(basename "$(dirname "$s")")
    if [ -n "$want" ] && ! [[ " $want " == *" $row "* ]]; then continue; fi
    [ -e "$(dirname "$s")/flume.json" ] || scenes+=("$s")
  done < <(find "$dir" -name scene.yaml -path '*/dp*/*' | sort)
  local n=0
  for s in "${scenes[@]}"; do
    run_one "$s" &
    n=$((n + 1))
    if [ "$n" -ge "$jobs" ]; then wait -n; n=$((n - 1)); fi
  done
  wait
}

collect() {
  local dir=$1 dest=$2
  (cd "$dir" && find . \( -name flume.json -o -name wall_s -o -name run.log -o -name flume.log -o -name 'gauges_*.csv' \
    -o -name summary.json -o -name scene.yaml -o -name entrainment.csv \) -not -path '*/snapshots/*' -print0 |
    tar --null -cf - -T -) | (mkdir -p "$dest" && cd "$dest" && tar -xf -)
}

case "${1:-}" in
  prepare) shift; prepare "$@" ;;
  run) shift; run_all "$@" ;;
  collect) shift; collect "$@" ;;
  table) shift; "${PYTHON:-python3}" scripts/usgs_flume_table.py "$@" ;;
  all)
    dp=${2:?DP}; jobs=${3:-1}
    prepare "$dp" runs/usgs-flume
    run_all runs/usgs-flume "$jobs"
    "${PYTHON:-python3}" scripts/usgs_flume_table.py runs/usgs-flume ;;
  *) sed -n '2,19p' "$0"; exit 2 ;;
esac
