#!/usr/bin/env bash
# Wall time of the same scenes with two pfem binaries, interleaved run by
# run so that the machine's load falls on both alike:
#
#   scripts/speed_ratio.sh OLD_BIN NEW_BIN [REPEATS] [SCENE:STEPS ...]
#
# OLD_BIN is typically built from a `git worktree` of an earlier commit.
# Each scene is cut to STEPS steps (through a copy with vtk and checkpoints
# off) and run REPEATS times (default 3) by each binary in turn. Prints a
# markdown table: each binary's fastest and median seconds, and the ratio
# old/new of the medians with the range of the per-repeat ratios.
set -euo pipefail
old=${1:?old binary}
new=${2:?new binary}
repeats=${3:-3}
shift $(( $# >= 3 ? 3 : $# ))
scenes=("$@")
if [ ${#scenes[@]} -eq 0 ]; then
  scenes=(configs/footing_tresca.toml:1 configs/footing_penetration.toml:2
          configs/column_collapse.toml:30 configs/pipe_penetration.toml:2)
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
times="$work/times.csv"
for entry in "${scenes[@]}"; do
  scene=${entry%:*}
  steps=${entry##*:}
  name=$(basename "$scene" .toml)
  cut="$work/$name.toml"
  # The first `steps =` is [time]'s; output off so that only the step counts.
  awk -v n="$steps" '
    /^\[/ { section = $0 }
    section == "[time]" && /^steps *=/ && !done { print "steps = " n; done = 1; next }
    section == "[output]" && /^(vtk|checkpoint_every|every) *=/ { next }
    { print }
    section == "[output]" && /^\[output\]/ { print "vtk = false"; print "checkpoint_every = 0" }
  ' "$scene" > "$cut"
  grep -q '^\[output\]' "$cut" || printf '\n[output]\nvtk = false\ncheckpoint_every = 0\n' >> "$cut"
  for r in $(seq "$repeats"); do
    for which in old new; do
      bin=$old; [ $which = new ] && bin=$new
      start=$(date +%s.%N)
      "$bin" run "$cut" --quiet --overwrite --out "$work/out_$which" > /dev/null
      end=$(date +%s.%N)
      echo "$name,$steps,$r,$which,$(echo "$end - $start" | bc)" >> "$times"
    done
  done
done
python3 - "$times" <<'PY'
import csv, statistics, sys
rows = list(csv.reader(open(sys.argv[1])))
scenes = list(dict.fromkeys((r[0], r[1]) for r in rows))
print("| scene | steps | old s (min / median) | new s (min / median) | old/new (median) | per-repeat range |")
print("|---|---|---|---|---|---|")
for name, steps in scenes:
    t = {w: [float(r[4]) for r in rows if r[0] == name and r[3] == w] for w in ("old", "new")}
    ratios = [o / n for o, n in zip(t["old"], t["new"])]
    mo, mn = statistics.median(t["old"]), statistics.median(t["new"])
    print(f"| {name} | {steps} | {min(t['old']):.2f} / {mo:.2f} | {min(t['new']):.2f} / {mn:.2f} "
          f"| {mo / mn:.2f}× | {min(ratios):.2f}–{max(ratios):.2f}× |")
PY
