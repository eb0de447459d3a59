#!/usr/bin/env bash
# metrosy remesh beside Instant Meshes and QuadriFlow (PyPI: pyinstantmeshes, pyquadriflow) on the
# same meshes at the same target face count, in one run; every output measured by remesh.py's one
# measuring code; the table goes into docs/REMESH.md between <!-- peers:begin --> / <!-- peers:end -->.
# Uses the private virtual environment of run.sh (benches/peers/.venv, git-ignored); binary wheels
# only: a peer without a wheel for this platform is skipped, and its rows say so.
# Meshes from METROSY_MESHES or ../shared/meshes; specs from its sibling peers/ folder.
# Usage: benches/peers/remesh.sh [TARGET_FACES] [MESH ...]   (mesh names without .obj)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
meshes="${METROSY_MESHES:-$root/../shared/meshes}"
target="${1:-5000}"
shift || true
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(amphora fertility_9k botijo spot_low bimba_1k)
venv="$here/.venv"
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --only-binary=:all: numpy scipy
for peer in pyinstantmeshes pyquadriflow; do
    if ! "$venv/bin/pip" install --quiet --only-binary=:all: "$peer"; then
        echo "remesh.sh: no binary wheel of $peer for this platform: its rows are marked skipped" >&2
    fi
done
out="$root/target/peers/remesh"
mkdir -p "$out"
cargo build --quiet --release --bin metrosy --manifest-path "$root/Cargo.toml"
"$venv/bin/python" "$here/remesh.py" table "$root/target/release/metrosy" "$meshes" "$out" \
    "$root/docs/REMESH.md" "$target" "benches/peers/remesh.sh $target ${names[*]}" "${names[@]}"
