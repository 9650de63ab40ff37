#!/usr/bin/env bash
# The main job: the studio on the Cage scene; without a display, a headless plan of it.
set -euo pipefail
cd "$(dirname "$0")/.."
scene=scenes/cage/scene.yaml
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && [ -x build/bin/regrasp-studio ]; then
  exec build/bin/regrasp-studio "$scene"
fi
echo "no display: planning $scene headless (open it in build/bin/regrasp-studio on a desktop)"
exec build/bin/regrasp plan "$scene" --out build/cage-result.json
