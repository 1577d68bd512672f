#!/usr/bin/env bash
# The main job on bundled data: the depth-2 bubble of the concave cell in data/cells/, its
# metrics and exact verification verdict, and the fairing study. Results go to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
build/apps/bubbles surface --cell-file data/cells/concave.txt --depth 2 \
  --out out/concave-bubble.ply --metrics out/concave-bubble.json
build/apps/bubbles surface --cell-file data/cells/concave.txt --depth 2 --ascii \
  --out out/concave-bubble.off > /dev/null
build/apps/bubbles fairing-study --cells "${STUDY_CELLS:-100}" --seed 1 --out out/fairing-study.csv
echo "main job done: see out/ (open out/concave-bubble.ply in MeshLab)"
