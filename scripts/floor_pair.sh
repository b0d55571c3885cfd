#!/bin/bash
# The floor bench's CPU ratios (library/floor, benches/floor/) of this checkout beside
# those of another commit, the two bench binaries run in alternation in one session, so
# that a shared machine's load falls on both alike: the way to tell whether a change
# made the library faster. (Its runs spread by ±0.1–0.2 from one session to the next;
# within a session, far less.)
#   scripts/floor_pair.sh REV [ROUNDS]     # ROUNDS (default 3) of both builds, ~40 s a round
#   FLOOR_CASE=nee scripts/floor_pair.sh HEAD~1 5
# REV is exported (git archive) to $TMPDIR/furnace-floor-pair/<commit> and built there
# once, in its own target directory; this checkout is built as it stands, uncommitted
# changes included. Prints each case's ratios for both builds and the change of the
# median.
set -euo pipefail
cd "$(dirname "$0")/.."
rev=${1:?usage: scripts/floor_pair.sh REV [ROUNDS]}
rounds=${2:-3}
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "floor_pair: ROUNDS must be a whole number ≥ 1, not '$rounds'"; exit 2; }
sha=$(git rev-parse --verify --quiet "$rev^{commit}") || { echo "floor_pair: '$rev' is not a commit here"; exit 2; }
dir=${TMPDIR:-/tmp}/furnace-floor-pair/$sha
if [ ! -f "$dir/src/Cargo.toml" ]; then
  rm -rf "$dir/src"
  mkdir -p "$dir/src"
  git archive "$sha" | tar -x -C "$dir/src"
fi
# The bench binary a build makes (cargo prints its path).
bench_binary() {
  (cd "$1" && CARGO_TARGET_DIR="$2" cargo bench --bench floor --no-run 2>&1) |
    sed -n 's/.*Executable .*(\(.*\)).*/\1/p' | tail -1
}
echo "building ${sha:0:7} and this checkout…"
other=$(bench_binary "$dir/src" "$dir/target")
this=$(bench_binary . "$PWD/target")
[ -x "$other" ] && [ -x "$this" ] || { echo "floor_pair: a build failed (cargo bench --bench floor --no-run)"; exit 1; }
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for ((i = 1; i <= rounds; i++)); do
  for build in other this; do
    bin=$other; [ $build = this ] && bin=$this
    "$bin" --ratios | sed -n "s/^  \(.*\/path_[a-z]*\) .* ratio = \([0-9.]*\).*/$build|\1|\2/p" >>"$out"
  done
done
python3 - "$out" "${sha:0:7}" <<'PY'
import sys, statistics
rows = {}
for line in open(sys.argv[1]):
    build, case, ratio = line.strip().split("|")
    rows.setdefault(case, {}).setdefault(build, []).append(float(ratio))
print(f"library/floor in CPU time, {sys.argv[2]} against this checkout, in alternation:")
for case, r in rows.items():
    a, b = r.get("other", []), r.get("this", [])
    if not a or not b:
        continue
    ma, mb = statistics.median(a), statistics.median(b)
    print(f"  {case.strip():28} {sys.argv[2]} {' '.join(f'{x:.2f}' for x in a)}   this {' '.join(f'{x:.2f}' for x in b)}   median {ma:.2f} → {mb:.2f} ({100 * (mb / ma - 1):+.1f} %)")
PY
