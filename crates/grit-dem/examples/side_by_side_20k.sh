#!/bin/bash
# Issue 6's settling-bed run side by side (docs/PERFORMANCE.md, grit-dem "Speed"): LIGGGHTS 3.8
# np 1, then grit-dem on 1 thread, then on 2 threads, on the full set-up (99,225 grains, 20,000
# steps, jittered 2.2 r lattice). Each prints its CPU time through /usr/bin/time; compare the
# per-CPU-second rates (M grain-steps / CPU s), which is what the PERFORMANCE table lists.
# Usage, from the repository root: bash crates/grit-dem/examples/side_by_side_20k.sh [LOG]
set -euo pipefail
LOG=${1:-target/bench/dem20k.log}
mkdir -p "$(dirname "$LOG")"
cargo build --release -p grit-dem --example bench_dem
B=${CARGO_TARGET_DIR:-target}/release/examples/bench_dem
IN=crates/grit-dem/examples/liggghts_settling_bed.in
drop='^\s+(Voluntary|Involuntary|Average|Major|Minor|Swaps|File|Socket|Signals|Page|Exit|Percent|Command)'
{
    echo "=== $(date -u) grit-dem at $(git log -1 --format=%h -- crates/grit-dem)"
    echo "=== LIGGGHTS np 1, 20000 steps; load at start: $(cat /proc/loadavg)"
    /usr/bin/time -v mpirun --allow-run-as-root -np 1 liggghts -in "$IN" -var steps 20000 \
        -log none 2>&1 | grep -vE "$drop"
    echo "=== grit 1 thread, 20000 steps; load at start: $(cat /proc/loadavg)"
    /usr/bin/time -v "$B" --grains 99225 --steps 20000 --threads 1 2>&1 | grep -vE "$drop"
    echo "=== grit 2 threads, 20000 steps; load at start: $(cat /proc/loadavg)"
    /usr/bin/time -v "$B" --grains 99225 --steps 20000 --threads 2 --first-threads 2 2>&1 |
        grep -vE "$drop"
    echo "=== done $(date -u), load $(cat /proc/loadavg)"
} >> "$LOG" 2>&1
