#!/usr/bin/env bash
# Every bad scene through `pfem check` and `pfem run`: exit code, seconds,
# whether an output directory appeared, and the first line of the message,
# as a markdown table. With two binaries (OLD NEW) each row shows both, so
# that a change to validation is read as before → after.
#
#   scripts/refusals.sh [OLD] NEW [TIMEOUT_S]   (default timeout 20 s)
#
# A command still running after TIMEOUT_S is killed and shown as "timeout".
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -ge 2 ] && [ -x "$2" ]; then old=$1; new=$2; limit=${3:-20}; else old=""; new=${1:-target/release/pfem}; limit=${2:-20}; fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# One command: prints "exit|seconds|dir|first line".
one() {
  local bin=$1 cmd=$2 scene=$3 out="$tmp/out"
  rm -rf "$out"
  local start end code
  start=$(date +%s.%N)
  set +e
  if [ "$cmd" = run ]; then
    timeout "$limit" "$bin" run "$scene" --out "$out" --quiet >/dev/null 2>"$tmp/err"
  else
    timeout "$limit" "$bin" check "$scene" >/dev/null 2>"$tmp/err"
  fi
  code=$?
  set -e
  end=$(date +%s.%N)
  [ $code -eq 124 ] && code=timeout
  local dir=no
  [ -e "$out" ] && dir=yes
  local first
  first=$(head -n 1 "$tmp/err" | cut -c1-140 | sed 's/|/\\|/g')
  printf '%s|%.3f|%s|%s' "$code" "$(echo "$end - $start" | bc)" "$dir" "$first"
}

if [ -n "$old" ]; then
  echo "| scene | before: check exit, s | before: run exit, s, out dir | before: message | after: check exit, s | after: run exit, s, out dir | after: message |"
  echo "|---|---|---|---|---|---|---|"
else
  echo "| scene | check exit, s | run exit, s, out dir | message |"
  echo "|---|---|---|---|"
fi
for scene in tests/bad_scenes/*.toml; do
  name=$(basename "$scene" .toml)
  row="| $name"
  for bin in $old $new; do
    IFS='|' read -r ce cs _ _ <<<"$(one "$bin" check "$scene")"
    IFS='|' read -r re rs rd msg <<<"$(one "$bin" run "$scene")"
    row="$row | $ce, $cs | $re, $rs, $rd | $msg"
  done
  echo "$row |"
done
