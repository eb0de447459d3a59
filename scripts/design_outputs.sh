#!/usr/bin/env bash
# Runs `metrosy design` on every shared spec and prints one checksum per output file, with the run's
# timings removed from report.json (they differ run to run; nothing else may). Used to show that a
# refactoring leaves the outputs byte-identical:
#
#   scripts/design_outputs.sh target/release/metrosy out/before > before.txt
#   # ... change the code, rebuild ...
#   scripts/design_outputs.sh target/release/metrosy out/after > after.txt
#   diff before.txt after.txt && echo identical
#
# The shared data is found as the tests find it: METROSY_SHARED, else ../shared beside the workspace.
set -euo pipefail
bin=${1:?usage: design_outputs.sh METROSY_BINARY OUT_DIR}
out=${2:?usage: design_outputs.sh METROSY_BINARY OUT_DIR}
root="$(cd "$(dirname "$0")/.." && pwd)"
shared=${METROSY_SHARED:-$root/../shared}
[ -d "$shared/meshes" ] || { echo "no shared data at $shared (set METROSY_SHARED)" >&2; exit 2; }
mkdir -p "$out"
run() { # name mesh spec [options...]
  local name=$1 mesh=$2 spec=$3; shift 3
  local status=0
  "$bin" design "$shared/meshes/$mesh" --spec "$spec" --out "$out/$name" "$@" > "$out/$name.stdout" 2>&1 || status=$?
  echo "$name exit $status"
  for f in "$out/$name"/*; do
    case "$f" in
      *.json) jq -S 'del(.timings) | walk(if type == "object" then del(.seconds, .time, .timings) else . end)' "$f" | sha256sum | sed "s|-|$name/$(basename "$f")|" ;;
      *) sha256sum "$f" | sed "s|$out/||" ;;
    esac
  done
}
for spec in "$shared"/specs/*.sings; do
  name=$(basename "$spec" .sings); run "specs_$name" "${name%_corners}.obj" "$spec"
done
for spec in "$shared"/peers/*.sings; do
  name=$(basename "$spec" .sings); run "peers_$name" "$name.obj" "$spec"
done
# The refinement path and a boundary-aligned design, which the shared specs do not reach.
# The whole Euler characteristic at one vertex: more than its ring can carry, so the mesh is refined.
printf '{"n": 4, "singularities": [{"vertex": 0, "k": 8}]}' > "$out/one_cone.json"
run refine_bimba bimba_1k.obj "$out/one_cone.json" --refine
printf '{"n": 4, "singularities": [], "align_boundary": true}' > "$out/aligned.json"
run aligned_half_torus half_torus.obj "$out/aligned.json"
