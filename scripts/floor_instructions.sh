#!/bin/bash
# The floor bench's ratio in instructions, which a shared machine's load does not move:
# each case's check (200 000 paths of the hand-written floor and 200 000 of the library's
# PathTracer, benches/floor/) under callgrind; "library" is the program's total minus the
# floor's inclusive count, so it carries the setup too (scenes, closed forms: ~30 per path).
#   scripts/floor_instructions.sh                        # the four cases (~2 min)
#   scripts/floor_instructions.sh "plane under disk/path_nee"
# Needs valgrind (callgrind_annotate).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(cargo bench --bench floor --no-run 2>&1 | sed -n 's/.*Executable .*(\(.*\)).*/\1/p' | tail -1)
[ -x "$bin" ] || { echo "no floor bench binary (cargo bench --bench floor --no-run)"; exit 1; }
command -v valgrind >/dev/null || { echo "needs valgrind"; exit 3; }
cases=("$@")
[ ${#cases[@]} -eq 0 ] && cases=("furnace sphere/path_bsdf" "plane under disk/path_bsdf" "furnace sphere/path_nee" "plane under disk/path_nee")
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for c in "${cases[@]}"; do
  FLOOR_CASE="$c" valgrind --tool=callgrind --callgrind-out-file="$out" "$bin" --check >/dev/null 2>&1
  total=$(callgrind_annotate --inclusive=yes "$out" | awk '/PROGRAM TOTALS/ {gsub(",","",$1); print $1}')
  floor=$(callgrind_annotate --inclusive=yes "$out" | awk '/floor::loops::(Plane|Furnace)::path/ {gsub(",","",$1); print $1; exit}')
  awk -v c="$c" -v t="$total" -v f="$floor" 'BEGIN {
    printf "  %-28s floor %6.0f instr/path   library %6.0f instr/path   ratio = %.2f\n", c, f/200000, (t-f)/200000, (t-f)/f }'
done
