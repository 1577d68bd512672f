#!/usr/bin/env bash
# The ParaView window with the filter applied, under Xvfb: docs/images/paraview-window.png.
#   bash paraview/scripts/screenshot.sh BUILD_DIR [OUT.png]
# Starts its own Xvfb display and ParaView GUI (paraview --script), grabs the whole screen with
# Pillow (Debian's python3-pil, XCB) once the pipeline has rendered, and stops both.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$(cd "$1" && pwd)"
out="${2:-$here/../../docs/images/paraview-window.png}"
plugin="$(find "$build" -name BubblesPlugin.so | head -1)"
[ -f "$plugin" ] || { echo "screenshot.sh: no BubblesPlugin.so under $build" >&2; exit 1; }
work="$(mktemp -d)"
pvpython "$here/make_screenshot_data.py" "$work"
# A settings file of our own (HOME): no welcome dialog, no message window popping up.
mkdir -p "$work/home/.config/ParaView"
printf '[General]\nGeneralSettings.ShowWelcomeDialog=0\nOutputMessages.AlwaysOpenForNewMessages=false\n' \
  > "$work/home/.config/ParaView/ParaView5.11.0.ini"
display=":$((90 + RANDOM % 9))"
Xvfb "$display" -screen 0 1600x1000x24 -nolisten tcp &
xvfb=$!
trap 'kill "$gui" 2>/dev/null || true; kill "$xvfb" 2>/dev/null || true; rm -rf "$work"' EXIT
sleep 2
HOME="$work/home" DISPLAY="$display" BUBBLES_PARAVIEW_PLUGIN="$plugin" BUBBLES_SHOT_DIR="$work" \
  paraview --script="$here/screenshot_scene.py" > "$work/gui.log" 2>&1 &
gui=$!
sleep "${BUBBLES_SHOT_WAIT:-60}"
/usr/bin/python3 -c "
from PIL import ImageGrab
shot = ImageGrab.grab(xdisplay='$display')
shot.crop(shot.getbbox()).save('$out')  # the window (the rest of the screen is black)
print('screenshot.sh: wrote $out')"
