#!/usr/bin/env bash
# Every src/<layer> may include only the layers below it (STYLE.md 2.1); Embree never in src/.
set -euo pipefail
cd "$(dirname "$0")/.."
declare -A allowed=(
  [core]="core"
  [simd]="core simd"
  [scene]="core simd scene"
  [scenes]="core simd scene scenes"
  [image]="core simd image"
  [bvh]="core simd scene bvh"
  [traverse]="core simd scene bvh traverse"
  [shade]="core simd scene shade"
  [integrator]="core simd scene image bvh traverse shade integrator"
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
for d in src/*/; do
  d=${d%/}; d=${d#src/}
  [ -n "${allowed[$d]+x}" ] || { echo "layering: src/$d is not a known layer (add it to scripts/check_layers.sh)"; status=1; }
done
if grep -rlE '#include *<embree' src || grep -rlwE 'embree' --include=CMakeLists.txt src; then
  echo "layering: Embree referenced inside the renderer"; status=1
fi
exit $status
