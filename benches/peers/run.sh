#!/usr/bin/env bash
# metrosy beside libigl, potpourri3d and scipy on the same meshes, in one run: builds a private
# virtual environment (benches/peers/.venv, git-ignored), times both sides, checks that their
# results agree and writes docs/PEERS.md. Meshes from METROSY_MESHES or ../shared/meshes.
# Usage: benches/peers/run.sh [REPS] [MESH.obj ...]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
meshes="${METROSY_MESHES:-$root/../shared/meshes}"
reps="${1:-5}"
shift || true
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(bimba_1k.obj fertility_9k.obj amphora.obj venus_100k.obj)
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    # scikit-sparse publishes no wheel (it builds against SuiteSparse): not installed, libigl's
    # min_quad_with_fixed is the peers' Cholesky.
    "$venv/bin/pip" install --quiet --only-binary=:all: libigl potpourri3d scipy numpy
fi
out="$root/target/peers"
mkdir -p "$out"
cargo build --quiet --release -p metrosy-benches --bin peer_ops --manifest-path "$root/Cargo.toml"
METROSY_MESHES="$meshes" "$root/target/release/peer_ops" "$out" "$reps" "${names[@]}" > "$out/ours.json"
"$venv/bin/python" "$here/theirs.py" "$out/ours.json" "$reps" "$out" "$meshes" > "$out/theirs.json"
"$venv/bin/python" "$here/compare.py" "$out/ours.json" "$out/theirs.json" "$out" "$root/docs/PEERS.md" \
    "benches/peers/run.sh $reps ${names[*]}"
