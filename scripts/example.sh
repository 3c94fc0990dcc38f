#!/usr/bin/env bash
# Installs what is missing, builds setloc (Release), and runs the main job on
# the bundled example: the guaranteed 3-D initial pose of a vehicle from three
# indistinguishable beacons over one-metre moves (Bouvet & Garcia 2001, §3.2 and §4.3).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target setloc_tool
echo "+ setloc locate --picture build/example.svg examples/paper001_scene.json" >&2
build/tools/setloc locate --picture build/example.svg examples/paper001_scene.json
echo "picture of the run (top view, path, final pose, subpavings stop by stop): build/example.svg" >&2
