#!/bin/sh
# Writes the seed corpora into fuzz/corpus/<target>/ (git-ignored) from the shared data folder:
#   fuzz/seed.sh [SHARED_DIR]      (default: ../shared beside the repository, or $METROSY_SHARED)
# Small shared meshes are converted to OFF and PLY (ascii, both binary encodings) with the
# crate's own writers; nothing of the shared data is committed.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
shared=${1:-${METROSY_SHARED:-$here/../../shared}}
cd "$here"
cargo run --quiet --release --example seeds -- "$shared" "$here/corpus"
