#!/usr/bin/env bash
# Regenerates every file in docs/figures/ with build/tools/setloc (the Release
# build, made here if missing or stale), by the commands that docs/ shows
# beside each figure:
#   docs/studies.md: simulate2d/, gdop-*.png, study3d/;
#   docs/locate.md:  paper001-stops.svg;
#   README.md:       paper001.png, the example's picture; site8.png, the many-beacon site's
#                    (also in docs/locate.md);
#   docs/handoff.md: ekf_handoff.svg (examples/ekf_handoff.py, the Python module).
# Usage: scripts/figures.sh     (about a minute on 2 cores once built)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target setloc_tool setloc_python >/dev/null
setloc=build/tools/setloc
out=docs/figures
run() {
  echo "+ setloc $*" >&2
  "$setloc" "$@" >/dev/null
}

run simulate2d --out "$out/simulate2d" --step 0.5

gdop_region=(--region 0,0,100,100 --size 480,480)
run gdop --beacons 35,50,65,50 --model range "${gdop_region[@]}" --out "$out/gdop-range.png"
run gdop --beacons 35,50,65,50 --model bearing "${gdop_region[@]}" --out "$out/gdop-bearing.png"
run gdop --beacons 20,20,80,30,50,80 --model triangulation --quantity position "${gdop_region[@]}" --sigma-deg 0.288675 \
    --out "$out/gdop-triangulation-position.png"
run gdop --beacons 20,20,80,30,50,80 --model triangulation --quantity gdop "${gdop_region[@]}" \
    --out "$out/gdop-triangulation-det.png"
run gdop --beacons 10,20,50,50,90,80 --model triangulation --quantity position "${gdop_region[@]}" --sigma-deg 0.288675 \
    --out "$out/gdop-triangulation-collinear.png"

# The per-scene CSV stays out of the repository: the plots and the summary are kept.
study=$(mktemp -d)
trap 'rm -rf "$study"' EXIT
run study3d --out "$study" --scenes 1000 --stops 6 --seed 1
cp "$study"/candidates.png "$study"/stops.png "$study"/error_vs_gdop.png "$study"/summary.csv \
   "$out/study3d/"

run locate --all-stops --picture "$out/paper001-stops.svg" examples/paper001_scene.json
run locate --picture "$out/paper001.png" examples/paper001_scene.json
run locate --picture "$out/site8.png" examples/site8_scene.json
echo "+ examples/ekf_handoff.py --seed 1 --svg $out/ekf_handoff.svg" >&2
PYTHONPATH=build/python python3 examples/ekf_handoff.py --seed 1 --svg "$out/ekf_handoff.svg" >/dev/null
echo "figures: docs/figures/ regenerated" >&2
