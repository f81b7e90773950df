#!/usr/bin/env bash
# The performance targets (issue 11), each figure printed beside its target; exits 1 when
# one is missed, so that a regression shows.
#
#   bench/performance.sh [BUILD_DIR] [OUT_DIR]    # default build, BUILD_DIR/performance
#
# Needs the porodem and dem_step_bench targets and /usr/bin/time. Specimens (seed 1) are
# generated once with `porodem specimen` into BUILD_DIR/bench/specimens; the coupled runs
# time `porodem run --specimen` on them (generation is reported apart, not in the run).
#   1. dry DEM step, 50 x 50 mm (about 1,600 particles), 1 thread: median us/step (<= 45)
#   2. bare DEM steps at about 25,000 particles: 1 thread / 2 threads (>= 1.8)
#   3. dynamic coupled run (1.0 1/s, alpha_q = 1, sealed, cavitation on, fluid_scheme as
#      set), 2 threads: median of REPEATS (3) wall times (<= 1.5 s), and over the median of
#      REPEATS dry dynamic runs with the same settings (<= 2x)
#   4. quasi-static coupled run (0.01 1/s, alpha_q = 1), 2 threads (<= 60 s, and <= 3x the
#      dry quasi-static run with the same settings) and 1 thread (stated); QS=0 skips them
#      (they take minutes)
#   5. scale: the dynamic coupled run of 200 x 200 mm (about 25,000 particles) and
#      500 x 500 mm (about 160,000) for SCALE_STEPS DEM steps (max_strain_percent chosen
#      for it), cost per particle-step of DEM plus fluid within 1.5x of the default
#      specimen's over the same steps; memory per particle (peak RSS / particles) stated.
#      SCALE_SIZES (default "200 500") selects.
# FLAGS adds porodem flags to every coupled run (e.g. FLAGS="--fluid_scheme explicit").
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
bench_dirs "${1:-}" "${2:-}" performance
bench="$build/bench/dem_step_bench"
cache="$build/bench/specimens"
bench_defaults REPEATS=3 QS=1 SCALE_SIZES="200 500" SCALE_STEPS=400 FLAGS=
mkdir -p "$cache"
for exe in "$bench" /usr/bin/time; do
  [[ -x "$exe" ]] || { echo "missing $exe (cmake --build $build --target porodem dem_step_bench; apt install time)" >&2; exit 2; }
done
results="$out/results.jsonl"
: >"$results"

specimen() {  # size_mm -> cached CSV path
  local size="$1" csv="$cache/seed1_${1}mm.csv"
  if [[ ! -s "$csv" ]]; then
    local t0=$SECONDS
    "$porodem" specimen --seed 1 --width_mm "$size" --height_mm "$size" --out "$csv" >&2
    echo "{\"figure\": \"specimen_generation_s\", \"size_mm\": $size, \"value\": $((SECONDS - t0))}" >>"$results"
  fi
  echo "$csv"
}

# One run: name size threads flags... (the saturation among them) -> its summary JSON plus
# peak RSS in results.
coupled() {
  local name="$1" size="$2" threads="$3"; shift 3
  local csv; csv="$(specimen "$size")"
  /usr/bin/time -f "%M" -o "$out/$name.rss" "$porodem" run --specimen "$csv" --width_mm "$size" \
    --height_mm "$size" --threads "$threads" $FLAGS "$@" --json \
    --out "$out/$name.h5" >"$out/$name.json" 2>"$out/$name.log"
  rm -f "$out/$name.h5" "$out/$name.xdmf"
  python3 - "$out/$name.json" "$out/$name.rss" "$name" "$size" "$threads" >>"$results" <<'PY'
import json, sys
text = open(sys.argv[1]).read()
s = json.loads(text[text.find("{"):text.rfind("}") + 1])
rss_kb = float(open(sys.argv[2]).read().split()[-1])
keep = ["wall_s", "wall_dem_s", "wall_fluid_s", "wall_remesh_s", "steps", "particles", "pores",
        "fluid_steps", "tensile_strength_mpa", "stop_reason", "fluid_advance_every_dem_steps",
        "flow_solve_steps", "fluid_undrained_steps", "fluid_early_solves"]
row = {"figure": "coupled_run", "name": sys.argv[3], "size_mm": int(sys.argv[4]),
       "threads": int(sys.argv[5]), "peak_rss_mb": rss_kb / 1024}
row.update({k: s.get(k) for k in keep})
print(json.dumps(row))
PY
}

echo "1. dry DEM step, 50 mm, 1 thread" >&2
"$bench" steps "$(specimen 50)" 50 50 1 5 | sed 's/^{/{"figure": "dem_steps", /' >>"$results"
echo "2. bare DEM steps, 200 mm, 1 and 2 threads" >&2
for t in 1 2; do
  "$bench" steps "$(specimen 200)" 200 200 "$t" 5 | sed 's/^{/{"figure": "dem_steps", /' >>"$results"
done
echo "3. dynamic coupled run, 50 mm, 2 threads, $REPEATS times" >&2
for r in $(seq 1 "$REPEATS"); do
  coupled "dynamic_t2_$r" 50 2 --saturation 1.0 --strain_rate_per_s 1.0
  coupled "dry_dynamic_t2_$r" 50 2 --saturation 0 --strain_rate_per_s 1.0
done
if [[ "$QS" != 0 ]]; then
  echo "4. quasi-static coupled run, 50 mm, 2 threads and 1 thread, and the dry run (minutes)" >&2
  coupled quasi_static_t2 50 2 --saturation 1.0 --strain_rate_per_s 0.01
  coupled dry_quasi_static_t2 50 2 --saturation 0 --strain_rate_per_s 0.01
  coupled quasi_static_t1 50 1 --saturation 1.0 --strain_rate_per_s 0.01
fi
echo "5. scale: $SCALE_STEPS steps of the dynamic coupled run at 50 mm and at $SCALE_SIZES mm" >&2
# strain per DEM step at 1.0 1/s is dt (about 4.7e-8): SCALE_STEPS steps reach this strain.
scale_strain=$(python3 -c "print(100 * 4.73e-8 * $SCALE_STEPS)")
for size in 50 $SCALE_SIZES; do
  coupled "scale_${size}mm" "$size" 1 --saturation 1.0 --strain_rate_per_s 1.0 --max_strain_percent "$scale_strain"
done
python3 "$root/bench/performance_report.py" "$results"
