#!/usr/bin/env bash
# A/B of two bench_bvh_build binaries, our build alone (--no-embree): alternating runs, each
# the median of 7 builds per scene; prints per scene the median over the runs and A/B (> 1:
# B is faster), and the geomean of A/B.
# Usage: bench/bvh/ab_build.sh BIN_A BIN_B [ROUNDS=3] [THREADS=1]
# Env:   RS_SCENES (default ../shared/scenes next to the repository)
set -euo pipefail
a=$1 b=$2 rounds=${3:-3} threads=${4:-1}
scenes=${RS_SCENES:-$(cd "$(dirname "$0")/../../.." && pwd)/shared/scenes}
files=("$scenes/modern-hall/modern-hall.obj" "$scenes/sponza-dabrovic/sponza-dabrovic.obj"
       "$scenes/breakfast-room/breakfast-room.obj" "$scenes/living-room-grey-white/living-room-grey-white.obj"
       "$scenes/stanford-dragon/stanford-dragon.glb")
# the suite's CPU pinning of 1-thread runs (bench/suite/common.py pinned; RS_BENCH_CPU)
pin=$(python3 -c 'import sys; sys.path.insert(0, sys.argv[1]); import common; print(" ".join(common.pinned([], int(sys.argv[2]))))' \
  "$(dirname "$0")/../suite" "$threads")
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for _ in $(seq "$rounds"); do
  for v in A B; do
    bin=$a
    [ "$v" = B ] && bin=$b
    $pin "$bin" --repeats 7 --threads "$threads" --no-embree --no-spatial "${files[@]}" 2>/dev/null |
      awk -F'|' -v v="$v" '/^\| [a-z]/ && $2 !~ /scene/ {gsub(/ /, "", $2); print v, $2, $5}' >> "$out"
  done
done
python3 - "$out" <<'PY'
import collections, math, statistics, sys
times = collections.defaultdict(list)
for line in open(sys.argv[1]):
    v, scene, ms = line.split()
    times[(v, scene)].append(float(ms))
ratios = []
for scene in sorted({s for _, s in times}):
    a, b = statistics.median(times[("A", scene)]), statistics.median(times[("B", scene)])
    ratios.append(a / b)
    print(f"{scene:28s} A {a:8.2f} ms  B {b:8.2f} ms  A/B {a / b:.3f}")
print("geomean A/B (> 1: B faster): %.3f" % math.exp(sum(map(math.log, ratios)) / len(ratios)))
PY
