#!/usr/bin/env bash
# The default-notch selection (issue 19; the rule is docs/MODEL.md section 2, "The default
# notch", fixed before any run): candidates smallest first, notch_particles n = 1, 2, 3, ...
# with for n > 1 the one-row band (notch_height_mm 1.4, "depth") before the two-row band
# (2.8, "height"); a candidate passes when single_macro_crack is true on at least 4 of 5
# seeds (301-305) at both rates. Stops at the first that passes.
#
# Usage: bench/notch_selection.sh [PORODEM] [OUT_DIR]
#   (defaults: build/porodem, bench/results/notch_selection)
# Environment: CANDIDATES (default "1:1.4 2:1.4 2:2.8 3:1.4 3:2.8 ... 8:2.8"), SEEDS
# (default "301 302 303 304 305"), JOBS (runs at a time, default nproc).
# The dynamic runs of a candidate go first: a candidate failing there needs no quasi-static
# run. Finished runs (their JSON exists) are skipped. Tables: bench/tabulate_notch_selection.py.
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
porodem="${1:-$root/build/porodem}"
out="${2:-$root/bench/results/notch_selection}"
bench_check_porodem
mkdir -p "$out"
default_candidates="1:1.4"
for n in 2 3 4 5 6 7 8; do default_candidates+=" $n:1.4 $n:2.8"; done
candidates="${CANDIDATES:-$default_candidates}"
seeds="${SEEDS:-301 302 303 304 305}"

run_one() {  # name, then porodem arguments
  local name="$1"; shift
  [[ -s "$out/$name.json" ]] && return 0
  if "$porodem" run "$@" --out "$out/$name.h5" --json > "$out/$name.json.part" 2> "$out/$name.log"; then
    mv "$out/$name.json.part" "$out/$name.json"
    rm -f "$out/$name.h5" "$out/$name.xdmf"
  else
    echo "FAILED $name: $(tail -1 "$out/$name.log")" >&2
  fi
}
export -f run_one
export out porodem

passes() {  # name prefix, rate -> how many seeds have single_macro_crack true
  local n=0
  for seed in $seeds; do
    grep -q '"single_macro_crack": *true' "$out/$1_seed${seed}_rate$2.json" 2>/dev/null && n=$((n + 1))
  done
  echo "$n"
}

for c in $candidates; do
  n="${c%%:*}" height="${c#*:}"
  name="notch${n}_h${height}"
  for rate in 1.0 0.01; do
    for seed in $seeds; do
      echo "${name}_seed${seed}_rate${rate} --seed $seed --strain_rate_per_s $rate --notch_particles $n --notch_height_mm $height"
    done | xargs -P "${JOBS:-$(nproc)}" -L1 bash -c 'run_one "$@"' _
    k="$(passes "$name" "$rate")"
    echo "$name rate $rate: single macro-crack on $k of 5" >&2
    (( k >= 4 )) || continue 2
  done
  echo "selected: notch_particles $n, notch_height_mm $height" >&2
  echo "$n:$height" > "$out/selected.txt"
  exit 0
done
echo "no candidate passed" >&2
exit 1
