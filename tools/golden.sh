#!/usr/bin/env bash
# Golden outputs: runs a fixed set of commands (every command, both models)
# and records what they write, so that a change meant to leave behaviour
# alone can be shown to do so.
#
#   tools/golden.sh record DIR [BIN]   run the commands with BIN (default
#                                      target/release/tiresweep) into DIR
#   tools/golden.sh compare OLD NEW    byte-compare two recordings after
#                                      masking the lines that report times
#                                      and speeds; exits 1 on a difference
#
# Everything runs on the CPU backend, so a recording does not depend on the
# machine's adapter. PNG pictures are compared too.
set -euo pipefail

# Lines (and JSON fields) that report a time or a speed, or the tool's own
# version and build, which differ from run to run.
mask() {
    sed -E \
        -e 's/("[a-z_]*(time|seconds|elapsed|wall)[a-z_]*"[[:space:]]*:[[:space:]]*)("[^"]*"|[^,}]*)/\1<masked>/g' \
        -e 's/[0-9.]+(e[+-]?[0-9]+)? ?(s|ms|µs|us)\b/<time>/g' \
        -e 's/[0-9.]+(e[+-]?[0-9]+)? ?[a-zA-Z-]*( pairs)?\/s\b/<rate>/g' \
        "$1"
}

record() {
    local out=$1 bin=${2:-target/release/tiresweep}
    bin=$(realpath "$bin")
    rm -rf "$out"
    mkdir -p "$out"
    out=$(realpath "$out")
    local t="$bin" # output is not a terminal: no progress bars
    run() { # name, args...
        local name=$1
        shift
        mkdir -p "$out/$name"
        local rc=0
        (cd "$out/$name" && "$@" >stdout.txt 2>stderr.txt) || rc=$?
        if [ "$rc" != 0 ]; then echo "exit=$rc" >>"$out/$name/stderr.txt"; fi
    }
    local B="--backend cpu"
    run params $bin params
    cp "$out/params/stdout.txt" "$out/params.toml"
    run sweep $t sweep --model both --fmin 10 --fmax 1500 --bins 300 --m-max 60 --n-max 8 $B --out .
    run sweep-log $t sweep --model both --log --fmin 20 --fmax 2000 --bins 200 --basis cos --pressure follower $B --out .
    run sweep-uff $t sweep --model ring --fmin 0 --fmax 800 --bins 161 $B --uff --out .
    run sweep-uffb $t sweep --model plate --fmin 50 --fmax 800 --bins 151 --m-max 40 --n-max 6 $B --uff-binary --out .
    run sweep-exact $t sweep --model both --fmin 10 --fmax 1000 --bins 100 --m-max inf --ring-n-max inf $B --out .
    # Inputs by relative paths (each command runs in its own folder), so
    # that the recordings' text does not name where they were made.
    local uff=../sweep-uff/ring.uff plate_uff=../sweep-uffb/plate.uff
    cp "$ROOT/docs/examples/modal-table.csv" "$out/modal-table.csv"
    run sweep-measured $t sweep --model ring $B --measured-frf "$uff" --out .
    run modes $t modes --m-max 20 --n-max 10 --out .
    cat >"$out/table.csv" <<'EOF'
# a measured modal table: order n, frequency (Hz), loss factor
circ_order,freq_hz,loss_factor
1,95.0,0.04
2,112.0,0.035
3,135.0,0.04
4,160.0,0.045
EOF
    run modes-measured $t modes --measured-modes ../table.csv --fmax 400 --out .
    run verify-cpu $t verify --model both --bins 64 --m-max 30 --n-max 6 --out . || true
    run map-line-plate $t map line --model plate --fmin 20 --fmax 1000 --bins 64 --nx 64 $B --out .
    run map-line-ring $t map line --model ring --fmin 20 --fmax 1000 --bins 64 --nx 64 $B --uff --out .
    run map-line-exact $t map line --model plate --fmin 20 --fmax 1000 --bins 32 --nx 64 --m-max inf $B --out .
    run map-surface $t map surface --freqs 100,400 --nx 32 --ny 16 --m-max 30 --n-max 6 $B --out .
    run truncation $t truncation --fmin 20 --fmax 1500 --bins 100 --m 20,40,80 --n 4,8 $B --out .
    run transient $t transient --model both --duration 0.05 --rate 8000 --map-points 32 --m-max 30 --n-max 6 $B --uff --out .
    printf 'time_s,force_n\n0,0\n0.000125,1\n0.00025,2\n0.000375,1\n0.0005,0\n' >"$out/force.csv"
    run transient-file $t transient --model ring --force ../force.csv --duration 0.02 $B --out .
    run transient-hann $t transient --model plate --force hann:0.001 --duration 0.02 --rate 8000 --m-max 30 --n-max 6 $B --uff-binary --out .
    for a in 0 60 120 180 240 300; do
        run "sweep-resp-$a" $t sweep --model ring --resp-theta "$a" --fmin 100 --fmax 430 --bins 400 $B --uff --out .
    done
    run identify $t identify ../sweep-resp-{0,60,120,180,240,300}/ring.uff --angles 0,60,120,180,240,300 --out .
    run fit-ring $t fit --model ring --measured-modes ../table.csv --starts 4 --out .
    run fit-modes $t fit --model ring --measured-modes ../modal-table.csv --starts 4 --no-profile --out .
    run fit-frf $t fit --model ring --measured-frf "$uff" --fmin 50 --fmax 700 --starts 2 --free d_nm,eta_d --no-profile --out .
    run fit-plate $t fit --model plate --measured-frf "$plate_uff" --fmin 100 --fmax 700 --n-max 6 --starts 2 --free tx_n_m,eta_tx --out .
    # The rolling and the loaded tire, the contact Green's functions.
    run sweep-speed $t sweep --model both --speed 100 --fmin 10 --fmax 800 --bins 80 --m-max 40 --n-max 6 $B --out .
    run sweep-speed-exact $t sweep --model both --speed 100 --fmin 10 --fmax 600 --bins 40 --m-max inf --ring-n-max inf $B --out .
    run modes-speed $t modes --speed 100 --m-max 20 --n-max 6 --out .
    run sweep-loaded $t sweep --model both --loaded --fmin 10 --fmax 800 --bins 80 --m-max 40 --n-max 6 $B --out .
    run sweep-loaded-speed $t sweep --model ring --loaded --speed 100 --fmin 10 --fmax 600 --bins 60 $B --out .
    run modes-loaded $t modes --loaded --fmax 800 --out .
    run contact $t contact --fmax 1000 --bins 64 --m-max 40 --n-max 6 --out .
    run contact-ring $t contact --model ring --fmax 1000 --bins 64 --out .
    run contact-time $t contact --time --fmax 1000 --bins 64 --m-max 40 --n-max 6 --out .
    run map-line-speed $t map line --model plate --speed 100 --fmin 20 --fmax 800 --bins 32 --nx 32 --m-max 30 --n-max 6 $B --out .
    run map-line-speed-ring $t map line --model ring --speed 100 --fmin 20 --fmax 800 --bins 32 --nx 32 $B --out .
    # The README's identification example (tools/identify-example.sh) and a
    # fit of the table it identifies.
    local j angles=() files=()
    for j in $(seq 0 23); do
        run "ident-$((15 * j))" $t sweep --model ring --resp-theta "$((15 * j))" --fmin 100 --fmax 430 --bins 1320 $B --uff --out .
        angles+=("$((15 * j))")
        files+=("../ident-$((15 * j))/ring.uff")
    done
    run identify-example $t identify "${files[@]}" --angles "$(IFS=,; echo "${angles[*]}")" --out .
    run fit-identified $t fit --model ring --measured-modes ../identify-example/modes-identified.csv --starts 2 --no-profile --out .
    # One listing, so a file that appears or goes away shows too.
    (cd "$out" && find . -type f ! -name files.txt ! -name files.lst | LC_ALL=C sort >files.lst && mv files.lst files.txt)
}

compare() {
    local a=$1 b=$2 bad=0
    if ! diff <(grep -v "^./files.txt$" "$a/files.txt") <(grep -v "^./files.txt$" "$b/files.txt"); then
        echo "golden: the two recordings hold different files"
        bad=1
    fi
    while read -r f; do
        [ "$f" = ./files.txt ] && continue
        [ -f "$b/$f" ] || continue
        if cmp -s "$a/$f" "$b/$f"; then continue; fi
        case "$f" in
        *.png | *.npy | *.uffb | *.bin)
            echo "golden: $f differs (binary)"
            bad=1
            ;;
        *)
            if ! diff -q <(mask "$a/$f") <(mask "$b/$f") >/dev/null; then
                echo "golden: $f differs:"
                diff <(mask "$a/$f") <(mask "$b/$f") | head -20 || true
                bad=1
            fi
            ;;
        esac
    done <"$a/files.txt"
    if [ $bad = 0 ]; then echo "golden: identical ($(wc -l <"$a/files.txt") files, times and speeds masked)"; fi
    return $bad
}

ROOT=$(realpath "$(dirname "$0")/..")
case "${1:-}" in
record) record "${2:?record DIR [BIN]}" "${3:-}" ;;
compare) compare "${2:?compare OLD NEW}" "${3:?compare OLD NEW}" ;;
*)
    sed -n '2,12p' "$0"
    exit 2
    ;;
esac
