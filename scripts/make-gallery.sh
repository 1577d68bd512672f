#!/usr/bin/env bash
# Renders the gallery of the paper's figures and of the real data (docs/gallery.md) from the
# bundled scenes with `bubbles render` into docs/images/gallery/figNN*.png and real-*.png. Every picture is small (400x300 or
# 300x225, 4x MSAA); the set stays well under 1.5 MB.
#
#   scripts/make-gallery.sh [BUBBLES_EXE]     default: build/apps/bubbles (or $BUBBLES)
#
# The commands here are the ones docs/gallery.md quotes; keep the two in step.
set -euo pipefail
cd "$(dirname "$0")/.."
BUBBLES=${1:-${BUBBLES:-build/apps/bubbles}}
if [[ ! -x "$BUBBLES" ]]; then
  echo "make-gallery: no bubbles executable at '$BUBBLES' (build it, or pass its path)" >&2
  exit 1
fi
OUT=docs/images/gallery
mkdir -p "$OUT"
S=data/scenes
big=(--size 400x300)
small=(--size 300x225)

render() {
  # render SCENE OUT.png OPTIONS...
  local scene=$1 out=$2
  shift 2
  "$BUBBLES" render "$S/$scene" --out "$OUT/$out" "$@"
}

# Fig. 1-2: the concave cell, spline bubble (red where it leaves the cell) vs subdivision bubble.
render fig01-concave-cell.json fig01-spline.png "${big[@]}" --spline --framed \
  --camera 110,25,2.9 --no-colour-bar
render fig01-concave-cell.json fig02-bubble.png "${big[@]}" --framed --camera 110,25,2.9 \
  --no-colour-bar

# Fig. 3: a checker-textured bubble, sheared by the linear field at half its period.
render fig03-textured.json fig03-textured.png "${big[@]}" --step 220 --texture --range 0,1.1 \
  --no-colour-bar --camera 30,25,2.6 --target -1.2,0,0

# Fig. 4-6: erosion against the sphere, seen from the side (flow to the right).
for s in 40 90 130 200; do
  render fig04-erosion.json "fig04-erosion-$(printf %03d $s).png" "${small[@]}" --step $s \
    --framed --camera 0,10,2.2 --target -0.2,0,0.45
done
render fig04-erosion.json fig05-pre-erosion.png "${big[@]}" --step 75 --framed \
  --camera 20,20,1.6 --target -0.3,0,0.5
render fig04-erosion.json fig06-post-erosion.png "${big[@]}" --step 130 --framed \
  --camera 20,20,1.6 --target 0,0,0.6

# Fig. 7-9: the split at the thin cylinder; from above (the 2D picture of Fig. 7), then in 3D.
render fig07-split.json fig07-split-before.png "${small[@]}" --step 55 --framed \
  --camera 0,89,2.6 --target -0.2,0,0
render fig07-split.json fig07-split-after.png "${small[@]}" --step 110 --framed \
  --camera 0,89,2.6 --target -0.2,0,0
render fig07-split.json fig08-pre-split.png "${big[@]}" --step 55 --camera 35,25,2.6 \
  --target -0.2,0,0
render fig07-split.json fig09-post-split.png "${big[@]}" --step 130 --camera 35,25,2.6 \
  --target 0.1,0,0

# Fig. 10: streamlines of the corners, a stream ribbon, the stream tube of the bottom face;
# one colour range (relative volume 1..1.7) for the whole history.
for kind in streamlines ribbons tubes; do
  render fig10-traces.json "fig10-$kind.png" "${small[@]}" --step 250 "--$kind" --range 1,1.7 \
    --camera 30,25
done

# Fig. 11: the framed, textured bubble flowing in its superimposed stream tube.
for s in 80 160 240; do
  render fig03-textured.json "fig11-framed-textured-$(printf %03d $s).png" "${small[@]}" \
    --step $s --texture --framed --tubes --range 0,1.1 --no-colour-bar --camera 60,30,5.5 \
    --target 0,0,0
done

# Fig. 12: three bubbles from one rake around the wing, seen from its tip (flow to the right),
# by speed: approaching, after the centre bubble's split at the leading edge, behind the wing.
# The camera follows the bubbles (target x per step), close enough for them to read.
for st in 15:0.03 80:0.1 170:0.2; do
  s=${st%%:*}
  x=${st##*:}
  render fig12-wing.json "fig12-wing-$(printf %03d $s).png" --size 400x300 --step $s \
    --scalar speed --camera 0,89,0.45 --target "$x,-0.01,0"
done

# Fig. 13-14: the vortical field without break (by volume), then its traces.
for s in 100 250 400; do
  render fig13-vortical.json "fig13-vortical-$(printf %03d $s).png" "${small[@]}" --step $s \
    --camera 0,10
done
render fig13-vortical.json fig14-streamlines.png "${small[@]}" --step 300 --streamlines \
  --camera 60,30
render fig13-vortical.json fig14-ribbon.png "${small[@]}" --step 300 --ribbons --camera 60,30
render fig13-vortical.json fig14-tube.png "${small[@]}" --step 300 --tubes --camera 60,30

# Fig. 15: the same field with break on: the chain of bubbles, by speed.
for s in 150 300 450; do
  render fig15-vortical-break.json "fig15-vortical-break-$(printf %03d $s).png" "${small[@]}" \
    --step $s --camera 60,25,9 --target -1,0,2.5
done

# Real data: walls drawn translucent, the default camera framing the run's bubbles.
real=(--size 480x360 --streamlines)
render real-bluntfin.json real-bluntfin.png "${real[@]}" --step 250 --camera 200,55 --opacity 0.45
render real-combustor.json real-combustor.png "${real[@]}" --step 500 --opacity 0.35
render real-carotid.json real-carotid.png "${real[@]}" --step 250 --opacity 0.35

du -ch "$OUT"/fig*.png "$OUT"/real-*.png | tail -1
