#!/usr/bin/env bash
# The raystream benchmark suite in one command: builds what is missing (Release), runs the nine
# sections (those of issue 8, and 9: against Embree's pathtracer) and writes RESULTS.md, CSVs and
# plots (see bench/README.md).
#
#   bash bench/run.sh [--quick] [--scenes DIR] [--threads 1,2] [--build DIR] [--out DIR] [--sections 1,6]
#
# --quick     reduced preset (< 3 minutes), used by CI to prove the suite works
# --scenes    folder of shared scenes (default: RS_SCENES_DIR of the build, else ../shared/scenes)
# --threads   comma-separated thread counts of sections 8 and 9; the largest is used elsewhere
# --build     build folder (default: build-bench); configured and built here if needed
# --out       where RESULTS.md goes (default: bench/); CSVs and plots go to OUT/results/
# --sections  run only these sections (the report then holds only them)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/.." && pwd)"
quick="" scenes="" threads="1,2" build="$repo/build-bench" out="$here" sections="1,2,3,4,5,6,7,8,9"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick="--quick"; shift ;;
    --scenes) scenes="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --sections) sections="$2"; shift 2 ;;
    -h|--help) sed -n 2,14p "$0"; exit 0 ;;
    *) echo "bench/run.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$build" = /* ]] || build="$PWD/$build"
[[ "$out" = /* ]] || out="$PWD/$out"

targets=(raystream bench_traverse bench_stream bench_bvh_build bench_shade bench_to_ppm)
if [[ ! -f "$build/build.ninja" ]]; then
  echo "== configuring $build (Release)"
  cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
btype=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")
[[ "$btype" == Release ]] || echo "warning: $build is a '$btype' build, not Release: figures will be slow" >&2
echo "== building ${targets[*]} in $build"
jobs=$(( $(nproc) < 2 ? 1 : 2 ))  # the machine is shared: keep the build polite
# Every target exists only when RS_BUILD_BENCH=ON (and Embree found); build those that are known.
known=()
for t in "${targets[@]}"; do
  if ninja -C "$build" -t query "$t" >/dev/null 2>&1; then known+=("$t"); else echo "note: target $t is not in $build" >&2; fi
done
ninja -C "$build" -j "$jobs" "${known[@]}"

if [[ -z "$scenes" ]]; then
  scenes=$(sed -n 's/^RS_SCENES_DIR:[A-Z]*=//p' "$build/CMakeCache.txt")
  [[ -n "$scenes" ]] || scenes="$repo/../shared/scenes"
fi
mkdir -p "$out"
exec python3 "$here/suite/suite.py" $quick --build "$build" --scenes "$scenes" --threads "$threads" \
  --out "$out" --sections "$sections" --repo "$repo"
