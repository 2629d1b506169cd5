#!/usr/bin/env bash
# Runs the benchmark suite of this checkout and of an older build's worktree side by side: one
# benchmark at a time, the old build's run right before the new one's, so the machine's drift
# over minutes (up to a third on these machines) touches both alike. Each build's results are
# saved as a criterion baseline in this checkout's target/criterion, for
# `cargo run --release --example bench_table -- OLD_NAME NEW_NAME` (README, "Measurements").
#
# usage: benches/side-by-side.sh OLD_WORKTREE OLD_NAME NEW_NAME [BENCH...]
#   BENCH: the bench targets to run (default: pipeline explain plan lsp). A benchmark the old
#   build does not have is run for the new one only.
# Extra criterion options go in $CRITERION_ARGS (e.g. "--measurement-time 3").
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n 's/^# usage: //p' "$0" >&2
  exit 2
fi
old=$(cd "$1" && pwd) old_name=$2 new_name=$3
shift 3
cd "$(dirname "$0")/.."
benches=("$@")
[ ${#benches[@]} -gt 0 ] || benches=(pipeline explain plan lsp)
export CRITERION_HOME=$PWD/target/criterion
# The old worktree finds the corpora where this checkout does.
export HTNC_CORPORA=${HTNC_CORPORA:-$PWD/../shared/corpora}
read -r -a extra <<<"${CRITERION_ARGS:-}"

# The benchmark ids a build's bench target defines (none if it has no such target).
ids() {
  [ -f "$1/benches/$2.rs" ] || return 0
  (cd "$1" && cargo bench -q --bench "$2" -- --list 2>/dev/null) | sed -n 's/: benchmark$//p'
}

run() {
  (cd "$1" && cargo bench -q --bench "$2" -- --save-baseline "$3" --exact "$4" "${extra[@]}")
}

for bench in "${benches[@]}"; do
  (cd "$old" && cargo bench -q --no-run --bench "$bench" 2>/dev/null) || true
  cargo bench -q --no-run --bench "$bench"
  old_ids=$(ids "$old" "$bench")
  ids . "$bench" | while read -r id; do
    if grep -qxF -- "$id" <<<"$old_ids"; then
      run "$old" "$bench" "$old_name" "$id"
    fi
    run . "$bench" "$new_name" "$id"
  done
done
