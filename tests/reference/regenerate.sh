#!/usr/bin/env bash
# Regenerates tests/reference from scratch: the scenes (make_scenes.py, plain python3) and the
# Cycles references (render_cycles.py under Debian's blender, niced). CI does not run this; it
# only reads the committed results. Extra arguments go to render_cycles.py (e.g. --only cornell).
# THREADS (default 2) is Blender's thread count.
set -euo pipefail
cd "$(dirname "$0")"
command -v blender >/dev/null || { echo "regenerate.sh: needs blender (apt-get install -y blender)" >&2; exit 2; }
version=$(blender --version 2>/dev/null | head -1)
[ "$version" = "Blender 3.4.1" ] || echo "regenerate.sh: warning: the references were made with Blender 3.4.1, this is $version" >&2
if [ $# -eq 0 ]; then rm -rf scenes refs; fi
python3 make_scenes.py scenes
nice -n 10 blender -b --factory-startup -t "${THREADS:-2}" -P render_cycles.py -- --scenes scenes --out refs "$@"
