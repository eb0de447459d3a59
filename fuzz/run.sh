#!/bin/sh
# Runs every fuzz target in turn, one at a time, for the given seconds each (default 60):
#   fuzz/run.sh [SECONDS] [TARGET...]
# No sanitizer: the crates forbid unsafe code, so libFuzzer's coverage plus Rust's own checks
# (bounds, overflow and debug assertions, allocation failures) are what catches bugs, at about
# twice the speed of an ASan build. Logs go to fuzz/logs/<target>.log (git-ignored).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
cd "$here"
seconds=${1:-60}
[ $# -gt 0 ] && shift
targets=${*:-obj off ply sings rawfield spec_json mesh_builder}
mkdir -p logs
for t in $targets; do
    mkdir -p "corpus/$t"
    cargo fuzz run -s none "$t" "corpus/$t" -- -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 \
        -print_final_stats=1 >"logs/$t.log" 2>&1 || echo "$t: fuzzer stopped with a finding, see logs/$t.log"
    grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "logs/$t.log" | tail -2
done
