#!/usr/bin/env bash
# Instruction counts of this checkout against an older build's worktree, which unlike times do
# not move between runs (callgrind, user space): per explanation for the EXPLAIN benchmark
# inputs and per pass for planning the planner benchmark's 100 Monroe goals (examples/repeat.rs
# and examples/common, copied into the old worktree: one explanation is the count with 21
# repetitions less the count with 1, over 20; one planning pass the count with 3 less that with
# 1, over 2), and per whole process for the commands of README "Fixed costs". Both builds read
# this checkout's files, so they do the same work. Prints Markdown tables with the old count
# over the new.
#
# usage: benches/instructions.sh OLD_WORKTREE [OLD_NAME]
set -euo pipefail
if [ $# -lt 1 ]; then
  sed -n 's/^# usage: //p' "$0" >&2
  exit 2
fi
command -v valgrind >/dev/null || { echo "valgrind is needed (Debian: apt-get install valgrind)" >&2; exit 2; }
old=$(cd "$1" && pwd)
old_name=${2:-$(git -C "$old" rev-parse --short HEAD)}
cd "$(dirname "$0")/.."
new_name=$(git rev-parse --short HEAD)$(git diff --quiet HEAD || echo "+")
corpora=${HTNC_CORPORA:-$PWD/../shared/corpora}
baxter=$corpora/baxter

mkdir -p "$old/examples/common"
cp examples/repeat.rs "$old/examples/"
cp examples/common/mod.rs "$old/examples/common/"
for tree in "$old" .; do
  (cd "$tree" && cargo build -q --release --bin htnc --example repeat)
done

# Instructions one run of a command executes.
count() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 >/dev/null | awk '/Collected/ {print $4}'
}

# Instructions of one of N passes of `repeat ARGS… N` by the build in TREE: the count with N
# passes less the count with 1, over N − 1.
per_pass() {  # TREE N ARGS...
  local repeat=$1/target/release/examples/repeat n=$2 one many
  shift 2
  one=$(count "$repeat" "$@" 1)
  many=$(count "$repeat" "$@" "$n")
  echo $(((many - one) / (n - 1)))
}

row() {  # NAME OLD NEW
  awk -v n="$1" -v a="$2" -v b="$3" 'BEGIN { printf "| %s | %d | %d | %.3f |\n", n, a, b, a / b }'
}

gmr=$(mktemp --suffix .json)
goals=$(mktemp --suffix .htn)
trap 'rm -f "$gmr" "$goals"' EXIT
# The benchmark's `toy-gmr-x5`: g m r repeated ten times.
actions=()
for _ in $(seq 10); do actions+=('["!g"]' '["!m"]' '["!r"]'); done
(IFS=,; printf '{"actions": [%s]}\n' "${actions[*]}") >"$gmr"

inputs=("toy-fig2e domains/toy.htn examples/toy-fig2e.json"
  "toy-gmr domains/toy.htn examples/toy-gmr.json"
  "toy-gmr-x5 domains/toy.htn $gmr"
  "blocks-tower domains/blocks.htn examples/blocks-tower.json")
if [ -d "$baxter" ]; then
  for demo in remove_red_drive_1 remove_red_drive_2 replace_red_with_green_1 replace_red_with_green_2 \
    replace_red_with_spare_1 replace_red_with_spare_2 swap_red_with_green_1 swap_red_with_green_2 il ai um; do
    inputs+=("$demo domains/baxter.htn $baxter/demo_$demo.json")
  done
else
  echo "NOTICE: $baxter not found (set HTNC_CORPORA); the Baxter demonstrations are left out" >&2
fi

echo "| per explanation | $old_name | $new_name | $old_name / $new_name |"
echo "|---|---:|---:|---:|"
for input in "${inputs[@]}"; do
  read -r name domain obs <<<"$input"
  row "\`$name\`" "$(per_pass "$old" 21 explain "$domain" "$obs")" "$(per_pass . 21 explain "$domain" "$obs")"
done

if [ -d "$corpora/monroe" ]; then
  # `plan/monroe-100-goals`: the corpus's first 100 goals, each in its start state and the
  # common one (the benchmark's input, as problems any build reads).
  python3 benches/monroe_goals.py "$corpora/monroe" 100 >"$goals"
  echo
  echo "| per planning pass | $old_name | $new_name | $old_name / $new_name |"
  echo "|---|---:|---:|---:|"
  row '`monroe-100-goals`' "$(per_pass "$old" 3 plan domains/monroe.htn "$goals")" \
    "$(per_pass . 3 plan domains/monroe.htn "$goals")"
else
  echo "NOTICE: $corpora/monroe not found (set HTNC_CORPORA); planning the Monroe goals is left out" >&2
fi

commands=("hooks" "check domains/monroe.htn" "check domains/baxter.htn"
  "plan domains/monroe.htn examples/monroe-problems.htn --name fix-line")
[ -d "$baxter" ] && commands+=("explain domains/baxter.htn $baxter/demo_remove_red_drive_1.json --format json"
  "explain domains/baxter.htn $baxter/demo_um.json --format json")
echo
echo "| whole process | $old_name | $new_name | $old_name / $new_name |"
echo "|---|---:|---:|---:|"
for c in "${commands[@]}"; do
  read -r -a args <<<"$c"
  row "\`htnc ${c//$corpora\//}\`" "$(count "$old/target/release/htnc" "${args[@]}")" \
    "$(count target/release/htnc "${args[@]}")"
done
