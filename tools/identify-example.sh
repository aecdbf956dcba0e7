#!/usr/bin/env bash
# The README's identification example, from files the repository makes:
# the reference tire's ring FRFs at 24 angles (sweep --uff), identified,
# and fitted back. Usage: tools/identify-example.sh [OUT] [BIN]
set -euo pipefail
out=${1:-tiresweep-out/identify-example}
bin=${2:-target/release/tiresweep}
mkdir -p "$out/frf"
angles=()
for j in $(seq 0 23); do
    a=$((15 * j))
    "$bin" sweep --model ring --resp-theta "$a" --fmin 100 --fmax 430 --bins 1320 \
        --uff --out "$out/sweep-$a" -q
    cp "$out/sweep-$a/ring.uff" "$out/frf/ring-$(printf %03d "$a").uff"
    angles+=("$a")
done
list=$(IFS=,; echo "${angles[*]}")
"$bin" identify "$out"/frf/ring-*.uff --angles "$list" --out "$out/identify" -q
"$bin" fit --model ring --measured-modes "$out/identify/modes-identified.csv" \
    --out "$out/fit" -q
echo "identified: $out/identify; fitted: $out/fit"
