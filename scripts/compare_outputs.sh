#!/usr/bin/env bash
# Runs every scene in configs/ and tests/scenes/ with the pfem of an earlier
# git revision and with the working tree's, and compares what they write:
# summary.json byte for byte, history.csv cell for cell (wall-clock timing
# columns left out: they vary run to run and live in timings.csv), and
# every .vtu / .pvtu / .pvd byte for byte.
#
#   scripts/compare_outputs.sh REV [STEPS]
#
# Long scenes are cut to STEPS steps (default 3) through a copy of the scene
# with `steps` lowered. PFEM_NEW_KEYS=a,b lets summary.json differ only by
# top-level keys a, b that the new revision adds (said so in the table). PFEM_OLD_BIN=path skips building REV; the old build
# otherwise lives in a git worktree under ${TMPDIR:-/tmp}. Exit 0 when every
# scene matches, 1 otherwise; a table of scene → verdict is printed.
set -euo pipefail
shopt -s nullglob
cd "$(dirname "$0")/.."
rev=${1:?usage: scripts/compare_outputs.sh REV [STEPS]}
steps=${2:-3}
work=$(mktemp -d "${TMPDIR:-/tmp}/pfem-compare.XXXXXX")
trap 'rm -rf "$work"' EXIT

cargo build --release --bin pfem
# Copies, so that a build during the comparison cannot swap a binary.
new_bin="$work/pfem-new"
cp target/release/pfem "$new_bin"
old_bin=${PFEM_OLD_BIN:-}
if [[ -z "$old_bin" ]]; then
    sha=$(git rev-parse --short "$rev")
    tree="${TMPDIR:-/tmp}/pfem-rev-$sha"
    [[ -d "$tree" ]] || git worktree add --detach "$tree" "$rev"
    (cd "$tree" && cargo build --release --bin pfem)
    old_bin="$tree/target/release/pfem"
fi
cp "$old_bin" "$work/pfem-old"
old_bin="$work/pfem-old"
echo "old: $old_bin ($rev)"
echo "new: $new_bin (working tree)"

fails=0
printf '| scene | steps | summary.json | history.csv | VTK files |\n|---|---|---|---|---|\n' >"$work/table.md"
for scene in configs/*.toml tests/scenes/*.toml; do
    name=$(basename "$scene" .toml)
    dir=$(dirname "$scene")
    # Cut long runs: a copy beside the original (relative paths still work).
    cut="$dir/.compare_$name.toml"
    awk -v n="$steps" '/^steps[[:space:]]*=/ { split($0, a, "="); s = a[2] + 0; if (s > n) s = n; print "steps = " s; next } { print }' "$scene" >"$cut"
    n=$(awk -F= '/^steps[[:space:]]*=/ { print $2 + 0; exit }' "$cut")
    ok=1
    for side in old new; do
        bin=$old_bin; [[ $side == new ]] && bin=$new_bin
        if ! "$bin" run "$cut" --out "$work/$side/$name" >"$work/$side-$name.log" 2>&1; then
            echo "$side run of $scene failed (see below)"; tail -5 "$work/$side-$name.log"
        fi
    done
    rm -f "$cut"
    o="$work/old/$name" w="$work/new/$name"
    # summary.json: the same bytes, or (keys named in PFEM_NEW_KEYS, comma
    # separated, that the new revision adds) the same once those are left out.
    sum=same
    if ! cmp -s "$o/summary.json" "$w/summary.json"; then
        if sum=$(python3 - "$o/summary.json" "$w/summary.json" "${PFEM_NEW_KEYS:-}" <<'PY'
import json, sys
old, new = (json.load(open(p)) for p in sys.argv[1:3])
added = [k for k in sys.argv[3].split(",") if k and k in new and k not in old]
for k in added:
    del new[k]
if old != new:
    sys.exit(1)
# Every value equal once the added keys are left out.
print("same but for added " + ", ".join(added))
PY
        ); then :; else sum=DIFFERS; ok=0; fi
    fi
    hist=same
    python3 - "$o/history.csv" "$w/history.csv" <<'PY' || { hist=DIFFERS; ok=0; }
import csv, sys
timing = {"t_mesh", "t_assemble", "t_solve", "t_output"}
def rows(path):
    with open(path, newline="") as f:
        r = list(csv.reader(f))
    keep = [i for i, h in enumerate(r[0]) if h not in timing]
    return [[row[i] for i in keep] for row in r]
sys.exit(0 if rows(sys.argv[1]) == rows(sys.argv[2]) else 1)
PY
    vtk=0 vdiff=0
    for f in "$o"/*.vtu "$o"/*.pvtu "$o"/*.pvd; do
        vtk=$((vtk + 1))
        cmp -s "$f" "$w/$(basename "$f")" || { vdiff=$((vdiff + 1)); echo "  $name: $(basename "$f") differs"; }
    done
    new_files=("$w"/*.vtu "$w"/*.pvtu "$w"/*.pvd)
    nw=${#new_files[@]}
    [[ $nw -eq $vtk ]] || { vdiff=$((vdiff + 1)); echo "  $name: $vtk old VTK files, $nw new"; }
    [[ $vdiff -eq 0 ]] || ok=0
    vtkcell="$vtk identical"; [[ $vdiff -eq 0 ]] || vtkcell="$vdiff of $vtk DIFFER"
    printf '| %s | %s | %s | %s | %s |\n' "$scene" "$n" "$sum" "$hist" "$vtkcell" >>"$work/table.md"
    [[ $ok -eq 1 ]] || fails=$((fails + 1))
done
cat "$work/table.md"
echo "$fails scene(s) differ"
[[ $fails -eq 0 ]]
