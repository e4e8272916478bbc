#!/usr/bin/env bash
# Runs the README's GNU parallel example as written (its first line, the frame settings,
# replaced by a small frame) on this machine, through a hosts file holding only ":" (the
# local host), and checks that the merged crops equal a single render bit for bit.
# Usage: scripts/check_readme_parallel.sh [BUILD_DIR]   (default: build; needs raystream and
# tests/image/exr_compare built there, and Debian's parallel)
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
build="$(cd "${1:-$repo/build}" && pwd)"
for tool in "$build/raystream" "$build/tests/image/exr_compare"; do
  [[ -x "$tool" ]] || { echo "check_readme_parallel: $tool not built" >&2; exit 2; }
done
command -v parallel >/dev/null || { echo "check_readme_parallel: GNU parallel is not installed" >&2; exit 2; }

# The sh block after the "GNU parallel" paragraph.
block=$(awk '/^GNU parallel, /{ p = 1 } p && /^```sh$/{ inb = 1; next } inb && /^```$/{ exit } inb' "$repo/README.md")
first=$(head -n 1 <<<"$block")
settings='^W=[0-9]+ H=[0-9]+ SPP=[0-9]+ SCENE=[^ ]+$'
if ! [[ "$first" =~ $settings ]]; then
  echo "check_readme_parallel: the README example no longer starts with 'W=... H=... SPP=... SCENE=...':" >&2
  echo "  $first" >&2
  exit 1
fi
small='W=64 H=36 SPP=4 SCENE=builtin:cornell'  # 36 = 4 rows of 9: crops of 16x9
script="$small"$'\n'"$(tail -n +2 <<<"$block")"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo ":" > "$work/hosts.txt"
mkdir -p "$work/.parallel"
touch "$work/.parallel/will-cite"  # no citation notice
echo "== the README's parallel example, first line '$small':"
sed 's/^/   /' <<<"$script"
(cd "$work" && PATH="$build:$PATH" PARALLEL_HOME="$work/.parallel" bash -euo pipefail -c "$script")
parts=("$work"/part_*.exr)
[[ ${#parts[@]} -eq 16 ]] || { echo "check_readme_parallel: ${#parts[@]} crops instead of 16" >&2; exit 1; }
eval "$small"
"$build/raystream" render "$SCENE" --res "${W}x$H" --spp "$SPP" -q -o "$work/single.exr"
"$build/tests/image/exr_compare" "$work/frame.exr" "$work/single.exr"
echo "check_readme_parallel: passed (16 crops merged = one render)"
