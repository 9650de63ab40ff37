#!/usr/bin/env bash
# Regenerates the studio screenshots of docs/user-guide.md with regrasp-studio's headless hooks.
# Usage: bash docs/images/regenerate.sh [BUILD_DIR]   (default: build). Needs xvfb-run.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
studio="${1:-$root/build}/bin/regrasp-studio"
out="$root/docs/images"
shot() { xvfb-run -a -s "-screen 0 1600x1000x24" "$studio" "$@"; }

# No scene: what a first start looks like.
shot --screenshot-window "$out/studio-empty.png" --size 1280x800
# The Cage after 200 expansion steps, replayed at the last step with the most components (the
# roadmap coloured by component), the whole window.
shot "$root/scenes/cage/scene.yaml" --run-steps 200 --timeline most-components \
     --screenshot-window "$out/studio-cage-roadmap.png"
# The same in the 3D view alone, with the end-effector positions too; then live, after 200 steps.
shot "$root/scenes/cage/scene.yaml" --run-steps 200 --timeline most-components --tool-points --hide-docks \
     --size 1400x900 --zoom 1.25 --screenshot "$out/cage-roadmap-view.png"
shot "$root/scenes/cage/scene.yaml" --run-steps 200 --hide-docks --size 1400x900 --zoom 1.25 \
     --screenshot "$out/cage-roadmap-200.png"
# A step selected in the event log: its sample as a ghost, the roadmap as it was then.
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
event=$(shot "$root/scenes/cage/scene.yaml" --run-steps 60 --print-stats --screenshot "$scratch/x.png" |
        sed -n 's/^added_events //p' | awk '{print $NF}')
shot "$root/scenes/cage/scene.yaml" --run-steps 60 --select-event "${event:-0}" \
     --screenshot-window "$out/studio-event-preview.png"
# A solution played back: the Wall scene (one transfer over the long wall), half way.
shot "$root/scenes/wall/scene.yaml" --solve --play-at 0.5 --screenshot-window "$out/studio-wall-playback.png"
shot "$root/scenes/wall/scene.yaml" --solve --play-at 0.45 --hide-docks --size 1400x900 --zoom 1.3 \
     --screenshot "$out/wall-playback-view.png"
# A real arm (KR5, needs dart-doc): its solution at 20 %, the scene's gripper on the flange.
shot "$root/scenes/kr5/scene.yaml" --solve --play-at 0.2 --hide-docks --size 1200x900 --zoom 1.0 \
     --screenshot "$out/kr5-playback-view.png"
# The Cage's own solution, when the planner finds one within its time limit.
if shot "$root/scenes/cage/scene.yaml" --param time_limit=600 --solve --play-at 0.5 \
     --screenshot-window "$out/studio-cage-playback.png"; then
  echo "cage solved: studio-cage-playback.png"
else
  echo "cage not solved within the time limit: no studio-cage-playback.png" >&2
  rm -f "$out/studio-cage-playback.png"
fi
