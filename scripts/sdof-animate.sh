#!/usr/bin/env bash
# Renders an sdof scene's animation (transition in b and/or auto focus, reference/sdof/
# transitions.h; thesis §6.5.2) as a PNG series and an animated GIF: frame i is the scene at
# "time_s" = i / fps, written by `fcv render` from a copy of the scene with that field set
# (the copy sits beside the scene so that its relative paths resolve, and is removed after).
# Each frame is flattened over white for the GIF (GIF has no partial transparency).
#
# Usage: scripts/sdof-animate.sh SCENE.json OUT_DIR [--fps F] [--seconds S] [--variant V] [--fcv PATH] [--threads N]
#   --seconds: the animation's length; default: the end of the scene's transition and auto
#              focus (transition.duration_s, autofocus.timeout_s + autofocus.duration_s) plus
#              half a second, at least 1 s
#   writes OUT_DIR/frame_0000.png ... and OUT_DIR/<scene name>.gif
# Needs jq and oiiotool (Debian: jq, openimageio-tools).
set -euo pipefail
usage() { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
[[ $# -ge 2 ]] || usage
scene=$1 out=$2
shift 2
fps=10 seconds="" variant="" threads=0
fcv=${FCV:-}
while [[ $# -gt 0 ]]; do
  case $1 in
    --fps) fps=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --variant) variant=$2; shift 2 ;;
    --fcv) fcv=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    *) usage ;;
  esac
done
[[ -f $scene ]] || { echo "sdof-animate: $scene: no such scene file" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
if [[ -z $fcv ]]; then
  for candidate in "$root/build/release/fcv" "$root/build/fcv"; do
    [[ -x $candidate ]] && { fcv=$candidate; break; }
  done
fi
[[ -n $fcv && -x $fcv ]] || { echo "sdof-animate: no fcv binary (build it, or pass --fcv PATH)" >&2; exit 2; }
for tool in jq oiiotool; do command -v $tool >/dev/null || { echo "sdof-animate: $tool is not installed" >&2; exit 2; }; done

if [[ -z $seconds ]]; then
  seconds=$(jq -r '[(.transition.duration_s // (if .transition then 1 else 0 end)),
                    (if .autofocus then ((.autofocus.timeout_s // 3) + (.autofocus.duration_s // 0.5)) else 0 end)]
                   | max + 0.5 | if . < 1 then 1 else . end' "$scene")
fi
frames=$(jq -n --argjson s "$seconds" --argjson f "$fps" '($s * $f | floor) + 1')
size=$(jq -r '(.image // [512, 512]) | "\(.[0])x\(.[1])"' "$scene")
name=$(basename "$scene" .json)
mkdir -p "$out"
copy=$(mktemp "$(dirname "$scene")/.sdof-animate-XXXXXX.json")
trap 'rm -f "$copy" "$copy.log"' EXIT
variant_args=()
[[ -n $variant ]] && variant_args=(--variant "$variant")
flat=()
for ((i = 0; i < frames; ++i)); do
  t=$(jq -n --argjson i "$i" --argjson f "$fps" '$i / $f')
  jq --argjson t "$t" '.time_s = $t' "$scene" >"$copy"
  png=$(printf '%s/frame_%04d.png' "$out" "$i")
  if ! "$fcv" render "$copy" "${variant_args[@]}" --threads "$threads" --out "$png" >/dev/null 2>"$copy.log"; then
    sed "s|$copy|$scene|g" "$copy.log" >&2
    exit 2
  fi
  flat+=("$png" --pattern constant:color=1,1,1,1 "$size" 4 --over --ch R,G,B)
done
oiiotool "${flat[@]}" --siappendall --attrib:type=rational FramesPerSecond "$fps/1" -o "$out/$name.gif"
echo "sdof-animate: $frames frames at $fps fps ($seconds s) in $out, $out/$name.gif"
