#!/usr/bin/env bash
# Every src/<layer> may include only the layers below it (STYLE.md 2.1); Embree never in src/.
set -euo pipefail
cd "$(dirname "$0")/.."
declare -A allowed=(
  [core]="core"
  [simd]="core simd"
  [scene]="core simd scene scenes"
  [image]="core simd image"
  [bvh]="core simd scene bvh"
  [traverse]="core simd scene bvh traverse"
  [shade]="core simd scene shade"
  [integrator]="core simd scene scenes image bvh traverse shade integrator"
  [lab]="core simd scene scenes image bvh traverse shade integrator lab"
  [cli]="core simd scene scenes image bvh traverse shade integrator lab cli"
)
status=0
for layer in "${!allowed[@]}"; do
  [ -d "src/$layer" ] || continue
  while IFS= read -r line; do
    file=${line%%:*}
    inc=$(sed -E 's/.*#include "([^/"]+)\/.*/\1/' <<<"$line")
    if [[ " ${allowed[$layer]} " != *" $inc "* ]]; then
      echo "layering: $file includes $inc/ (allowed for $layer: ${allowed[$layer]})"; status=1
    fi
  done < <(grep -rHE '#include "[^/"]+/' "src/$layer" || true)
done
for f in scenes/*.cpp scenes/*.h; do
  [ -e "$f" ] || continue
  if grep -HE '#include "(bvh|traverse|shade|integrator|cli|image)/' "$f"; then status=1; fi
done
if grep -rlE '#include *<embree' src scenes || grep -rlwE 'embree' --include=CMakeLists.txt src scenes; then
  echo "layering: Embree referenced inside the renderer"; status=1
fi
exit $status
