#!/usr/bin/env bash
# No AVX-512 where a CPU without it could run it. On a build folder:
#  1. every object file outside the *_avx512 object libraries (CMakeFiles/<name>_avx512.dir,
#     see cmake/isa_kernels.cmake) holds no AVX-512 instruction;
#  2. in each linked binary (default: raystream and every test_* / bench_* executable of the
#     build; a test runs on AVX2-only machines too), every function that holds
#     AVX-512 instructions is defined in an *_avx512 object and not also, weak or global, in a
#     baseline object: the linker keeps one copy of an inline function compiled into several
#     TUs, and the baseline callers must never get the AVX-512 one (see src/traverse/watertight.h).
#     In raystream these are the kernels of namespace rs::avx512 and a few helpers with internal
#     linkage or instantiated only there (-v lists them, names outside rs::avx512 first).
# An AVX-512 instruction is one that is EVEX-encoded (first opcode byte 0x62 after 0x67 or
# segment prefixes; 0x62 is no other instruction in 64-bit mode): zmm, xmm16-31 / ymm16-31,
# {%k} masks, {1toN} broadcasts, and EVEX-only forms on xmm / ymm (vpternlogd, vpermt2ps ...),
# or one using an opmask register %k0-%k7 (the VEX-encoded k instructions).
# Usage: scripts/check_baseline_isa.sh [-v] [BUILD_DIR [BINARY...]]   (default BUILD_DIR: build)
set -euo pipefail
export LC_ALL=C  # sort and comm must agree on the order
verbose=0
if [[ "${1:-}" == "-v" ]]; then verbose=1; shift; fi
build=${1:-build}
shift || true
binaries=("$@")
[[ -d "$build" ]] || { echo "check_baseline_isa: no build folder $build" >&2; exit 2; }
if [[ ${#binaries[@]} -eq 0 ]]; then
  binaries=("$build/raystream")
  mapfile -t -O 1 binaries < <(find "$build/tests" "$build/bench" -maxdepth 2 -type f -executable \
                                 \( -name 'test_*' -o -name 'bench_*' \) 2>/dev/null | sort)
fi

# objdump -d -w | avx512_lines: "function<TAB>instruction" for every AVX-512 instruction.
avx512_lines() {
  awk -F '\t' '
    /^[0-9a-f]+ <.*>:$/ { fn = $0; sub(/^[0-9a-f]+ </, "", fn); sub(/>:$/, "", fn); next }
    NF >= 3 {
      m = split($2, b, " "); i = 1
      while (i <= m && (b[i] == "67" || b[i] == "26" || b[i] == "2e" || b[i] == "36" || b[i] == "3e" ||
                        b[i] == "64" || b[i] == "65")) i++
      if (b[i] == "62" || $3 ~ /%k[0-7]([^0-9]|$)/) print fn "\t" $3
    }'
}

mapfile -t objects < <(find "$build" -name '*.o' -not -path '*/CMakeFiles/*_avx512.dir/*' | sort)
mapfile -t kernel_objects < <(find "$build" -path '*/CMakeFiles/*_avx512.dir/*' -name '*.o' | sort)
[[ ${#objects[@]} -gt 0 ]] || { echo "check_baseline_isa: no object files under $build (build it first)" >&2; exit 2; }
[[ ${#kernel_objects[@]} -gt 0 ]] || { echo "check_baseline_isa: no *_avx512 objects under $build" >&2; exit 2; }

status=0
bad_objects=0
for o in "${objects[@]}"; do
  hits=$(objdump -d -w "$o" | avx512_lines || true)
  [[ -z "$hits" ]] && continue
  bad_objects=$((bad_objects + 1))
  status=1
  echo "AVX-512 in baseline object ${o#"$build"/}: $(wc -l <<<"$hits") instructions, e.g."
  head -n 5 <<<"$hits" | c++filt | sed 's/^/    /'
done
echo "check_baseline_isa: ${#objects[@]} baseline objects, $bad_objects with AVX-512 instructions"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Symbols defined in the AVX-512 objects, and the extern (global or weak) ones of the rest.
nm --defined-only "${kernel_objects[@]}" 2>/dev/null | awk 'NF >= 3 { print $3 }' | sort -u > "$tmp/kernel_defs"
nm --defined-only --extern-only "${objects[@]}" 2>/dev/null | awk 'NF >= 3 { print $3 }' | sort -u > "$tmp/base_defs"
for bin in "${binaries[@]}"; do
  [[ -f "$bin" ]] || { echo "check_baseline_isa: no binary $bin" >&2; status=1; continue; }
  objdump -d -w "$bin" | avx512_lines | cut -f1 | sort | uniq -c | awk '{ print $2 "\t" $1 }' > "$tmp/funcs"
  nfunc=$(wc -l < "$tmp/funcs")
  cut -f1 "$tmp/funcs" | comm -23 - "$tmp/kernel_defs" > "$tmp/foreign"
  cut -f1 "$tmp/funcs" | comm -12 - "$tmp/base_defs" > "$tmp/merged"
  bad=$(cat "$tmp/foreign" "$tmp/merged" | sort -u | wc -l)
  echo "check_baseline_isa: $bin: $nfunc functions hold AVX-512 instructions, $bad of them outside the AVX-512 objects"
  if [[ -s "$tmp/foreign" ]]; then
    status=1
    echo "  not defined in any *_avx512 object:"
    c++filt < "$tmp/foreign" | sed 's/^/    /' | head -n 20
  fi
  if [[ -s "$tmp/merged" ]]; then
    status=1
    echo "  also defined in a baseline object (the linker kept the AVX-512 copy):"
    c++filt < "$tmp/merged" | sed 's/^/    /' | head -n 20
  fi
  if [[ $verbose == 1 ]]; then
    echo "  functions with AVX-512 instructions (count), those not named rs::avx512:: first:"
    c++filt < "$tmp/funcs" | awk -F '\t' '{ print (index($1, "rs::avx512::") ? "1" : "0") "\t" $2 "\t" $1 }' | sort |
      cut -f2- | sed 's/^/    /'
  fi
done
[[ $status == 0 ]] && echo "check_baseline_isa: passed"
exit $status
