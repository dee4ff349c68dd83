#!/usr/bin/env bash
# pfem and a peer side by side on the same granular columns: the aluminium-bar
# column (φ = 19.8°, ψ = 0, ρ = 2650, smooth wall, rough floor) at a = 0.5
# (L0 = 0.2, H0 = 0.1) and a = 2 (L0 = 0.1, H0 = 0.2), each code at three
# resolutions of its own, all in one invocation on one machine.
#
# The peer is Kratos Multiphysics' MPM (implicit, from PyPI), run by a
# harness kept outside this repository: PFEM_PEER names its script (it
# takes L0 H0 CELL DT T_END FLOOR INTEGRATION WORKDIR from the environment
# and prints `runout_m= height_m= wall_s=` last). Without it this script
# says so and compares nothing. It is a benchmark, not a test.
#
# Usage: scripts/peer_column.sh [OUT]      (default out/peer)
#   PFEM=target/release/pfem   SPACINGS="0.02 0.015 0.01"   (pfem particle spacings)
#   CELLS="0.02 0.01 0.005"    (peer grid cells; Δt 1e-3, 5e-4 below 0.01)
#   TIMEOUT=1800 (seconds per run)   PFEM_PEER=path of the peer harness script
# Writes OUT/peer_column.md (the table) and OUT/peer_column.csv; each run's
# log and output under OUT/runs/.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PEER="${PFEM_PEER:-}"
if [ -z "$PEER" ] || [ ! -f "$PEER" ]; then
  echo "peer_column.sh: no peer harness (set PFEM_PEER to its script; got '${PEER}'); nothing compared"
  exit 0
fi
OUT="${1:-out/peer}"
PFEM="${PFEM:-$ROOT/target/release/pfem}"
SPACINGS="${SPACINGS:-0.02 0.015 0.01}"
CELLS="${CELLS:-0.02 0.01 0.005}"
TIMEOUT="${TIMEOUT:-1800}"
[ -x "$PFEM" ] || { echo "peer_column.sh: build pfem first (cargo build --release): $PFEM" >&2; exit 2; }
mkdir -p "$OUT/runs"
OUT="$(cd "$OUT" && pwd)"
CSV="$OUT/peer_column.csv"
echo "code,a,resolution,dt,outcome,normalised_runout,height_over_L0,wall_s" > "$CSV"

now() { date +%s.%N; }
# Seconds since $1, and whether $1 < $2 (floating point).
since() { python3 -c "import sys, time; print(f'{time.time() - float(sys.argv[1]):.1f}')" "$1"; }
below() { python3 -c "import sys; print(int(float(sys.argv[1]) < float(sys.argv[2])))" "$1" "$2"; }

for case in "0.5 configs/column_collapse.toml 0.2 0.1 1.0" "2 configs/column_tall.toml 0.1 0.2 1.5"; do
  read -r a scene L0 H0 T_END <<<"$case"
  for h in $SPACINGS; do
    name="pfem_a${a}_h${h}"
    # The body's spacing is the scene's only `spacing =` line.
    sed "s/^spacing = .*/spacing = $h/" "$ROOT/$scene" > "$OUT/runs/$name.toml"
    t0=$(now)
    timeout "$TIMEOUT" "$PFEM" run "$OUT/runs/$name.toml" --out "$OUT/runs/$name" --overwrite > "$OUT/runs/$name.log" 2>&1
    rc=$?
    wall=$(since "$t0")
    python3 - "$OUT/runs/$name" "$rc" "$a" "$h" "$L0" "$wall" >> "$CSV" <<'PY'
import json, sys, tomllib
d, rc, a, h, L0, wall = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], float(sys.argv[5]), float(sys.argv[6])
dt = tomllib.load(open(f"{d}.toml", "rb"))["time"]["dt"]
if rc != 0:
    out = "timed out" if rc == 124 else f"failed (exit {rc})"
    print(f"pfem,{a},{h},{dt},{out},,,{wall:.1f}")
else:
    s = json.load(open(f"{d}/summary.json"))
    c = s["granular_column"]
    rest = f"at rest at {s['time']:.2f} s" if s["stopped_at_rest"] else "time cap"
    retries = s.get("retries", 0)
    print(f"pfem,{a},{h},{dt},finished ({rest}; {retries} Δt retries),{c['normalised_runout']:.4f},{c['final_height'] / L0:.4f},{wall:.1f}")
PY
    echo "pfem a=$a h=$h: exit $rc, $wall s"
  done
  for cell in $CELLS; do
    name="peer_a${a}_cell${cell}"
    dt=1e-3
    if [ "$(below "$cell" 0.01)" = 1 ]; then dt=5e-4; fi
    t0=$(now)
    L0=$L0 H0=$H0 CELL=$cell DT=$dt T_END=$T_END FLOOR=fixed INTEGRATION=implicit \
      WORKDIR="$OUT/runs/$name" timeout "$TIMEOUT" bash "$PEER" > "$OUT/runs/$name.log" 2>&1
    rc=$?
    wall=$(since "$t0")
    python3 - "$OUT/runs/$name.log" "$rc" "$a" "$cell" "$dt" "$L0" "$wall" >> "$CSV" <<'PY'
import os, re, sys
log, rc, a, cell, dt, L0, wall = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5], float(sys.argv[6]), float(sys.argv[7])
text = open(log, errors="replace").read()
m = re.findall(r"runout_m=(\S+) height_m=(\S+) wall_s=(\S+)", text)
hits = re.findall(r"hit max_iteration[^:]*: (\d+)", text)
if rc != 0 or not m:
    out = "timed out" if rc == 124 else f"failed (exit {rc})"
    err = re.findall(r"Error: (MPM [^\n]*?)(?:  |\n)", text)
    run_log = os.path.join(log[:-len(".log")], "run.log")
    progress = open(run_log, errors="replace").read() if os.path.exists(run_log) else text
    last = re.findall(r"t=([0-9.]+)s nmp", progress)
    if err:
        out += f": {err[-1].strip()}"
    if last:
        out += f" after t = {last[-1]} s"
    print(f"peer,{a},{cell},{dt},{out.replace(',', ';')},,,{wall:.1f}")
else:
    r, hgt, w = map(float, m[-1])
    note = f"finished; {hits[-1]} steps ended Newton at its iteration limit" if hits else "finished"
    print(f"peer,{a},{cell},{dt},{note},{(r - L0) / L0:.4f},{hgt / L0:.4f},{w:.1f}")
PY
    echo "peer a=$a cell=$cell: exit $rc, $wall s"
  done
done

python3 - "$CSV" > "$OUT/peer_column.md" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print("| code | a | resolution | Δt | outcome | (L∞−L0)/L0 | H∞/L0 | wall s | vs own finest |")
print("|---|---|---|---|---|---|---|---|---|")
for r in rows:
    own = [x for x in rows if x["code"] == r["code"] and x["a"] == r["a"] and x["normalised_runout"]]
    # Finest: the smallest resolution that finished.
    finest = min(own, key=lambda x: float(x["resolution"]))["normalised_runout"] if own else ""
    rel = ""
    if r["normalised_runout"] and finest:
        rel = f"{100 * (float(r['normalised_runout']) / float(finest) - 1):+.1f} %"
    print(f"| {r['code']} | {r['a']} | {r['resolution']} | {r['dt']} | {r['outcome']} | {r['normalised_runout']} | {r['height_over_L0']} | {r['wall_s']} | {rel} |")
print()
for code in ("pfem", "peer"):
    for a in ("0.5", "2"):
        own = [x for x in rows if x["code"] == code and x["a"] == a and x["normalised_runout"]]
        if not own:
            continue
        finest = float(min(own, key=lambda x: float(x["resolution"]))["normalised_runout"])
        within = [float(x["wall_s"]) for x in own if abs(float(x["normalised_runout"]) / finest - 1) <= 0.05]
        print(f"- {code}, a = {a}: least wall time within 5 % of its own finest answer: {min(within):.1f} s")
PY
cat "$OUT/peer_column.md"
