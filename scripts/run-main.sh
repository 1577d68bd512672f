#!/usr/bin/env bash
# The main job on bundled data: the paper's Fig. 12 experiment (data/scenes/fig12-wing.json: three
# bubbles from one rake around the wing of data/meshes/wing.stl in potential flow, with splits and
# erosion), written to out/fig12-wing/ for MeshLab (PLY) and ParaView (bubbles.pvd), a rendered
# frame, and the depth-2 bubble of the concave cell in data/cells/ with its exact verdict.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
build/apps/bubbles run data/scenes/fig12-wing.json --out out/fig12-wing
build/apps/bubbles render data/scenes/fig12-wing.json --step 120 --out out/fig12-wing/step120.png \
  --size 960x640
build/apps/bubbles surface --cell-file data/cells/concave.txt --depth 2 \
  --out out/concave-bubble.ply --metrics out/concave-bubble.json
echo "main job done: open out/fig12-wing/bubbles.pvd in ParaView, out/fig12-wing/bubbles_*.ply"
echo "or out/concave-bubble.ply in MeshLab; summary.csv and events.jsonl list what happened"
