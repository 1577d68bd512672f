#!/usr/bin/env bash
# Installs the build tree into a fresh prefix, then configures, builds and runs an outside
# project (tests/install/consumer) that finds it with find_package(bubbles).
# Usage: check_install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
test -f "$work/prefix/include/bubbles/geometry/surface.h"
test -f "$work/prefix/include/bubbles/flow/recording.h"
# Internal headers (those whose comment starts "// Internal") stay out of the install.
internal=$(grep -l -i "^// internal" "$source"/geometry/*.h "$source"/flow/*.h "$source"/io/*.h || true)
for h in $internal; do
  folder=$(basename "$(dirname "$h")")
  if test -e "$work/prefix/include/bubbles/$folder/$(basename "$h")"; then
    echo "install check: internal header $folder/$(basename "$h") was installed" >&2
    exit 1
  fi
done
test -x "$work/prefix/bin/bubbles"
"$work/prefix/bin/bubbles" --version
cmake -S "$source/tests/install/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/consumer" -j2 >/dev/null
"$work/consumer/consumer" "$work/consumer.ply"
echo "install check: 1 passed, 0 failed"
