#!/usr/bin/env bash
# Builds the fuzzers' seed corpora from the bundled problems:
#   OUT/scene/   one input per bundled scene: the scene YAML with `urdf: robot.urdf`, the
#                separator line, then the URDF it referenced (fuzz/fuzz_inputs.h)
#   OUT/result/  result files of the Wall scene: hand-written seeds, plus (when a regrasp
#                binary is given) a solved and an unsolved `regrasp plan --out` result
# Every input kept in fuzz/regressions/ joins its corpus too.
# usage: fuzz/make_corpus.sh OUT [path/to/regrasp]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
out="${1:?usage: make_corpus.sh OUT [regrasp binary]}"
regrasp="${2:-}"
separator=$'\n#@@ robot.urdf @@\n'
mkdir -p "$out/scene" "$out/result"

n=0
for scene in "$root"/scenes/*/scene.yaml "$root"/tests/data/cgcp/*.yaml "$root"/tests/data/reliability/*.yaml; do
  [ -f "$scene" ] || continue
  rel="$(sed -n 's/^  urdf: *//p' "$scene" | head -n 1)"
  case "$rel" in ""|package://*) continue ;; esac  # real robots live outside the project
  urdf="$(dirname "$scene")/$rel"
  [ -f "$urdf" ] || continue
  name="$(basename "$(dirname "$scene")")-$(basename "$scene" .yaml)"
  {
    sed 's|^  urdf: .*|  urdf: robot.urdf|' "$scene"
    printf '%s' "$separator"
    cat "$urdf"
  } > "$out/scene/$name"
  n=$((n + 1))
done

cp "$here"/seeds/result/*.json "$out/result/"
if [ -n "$regrasp" ]; then
  "$regrasp" plan "$root/scenes/wall/scene.yaml" --quiet --out "$out/result/wall-solved.json" >/dev/null ||
    echo "make_corpus: the Wall scene did not solve; its result is a seed all the same"
  "$regrasp" plan "$root/scenes/wall/scene.yaml" --quiet --time-limit 0.3 --out "$out/result/wall-unsolved.json" >/dev/null || true
fi
for kind in scene result; do
  if compgen -G "$here/regressions/$kind/*" >/dev/null; then cp "$here"/regressions/$kind/* "$out/$kind/"; fi
done
echo "make_corpus: $n scene seeds, $(ls "$out/result" | wc -l) result seeds in $out"
