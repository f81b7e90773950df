#!/usr/bin/env bash
# Checkpoint cost (issue 21, docs/MODEL.md 5.19). Run on a quiet machine:
#   bench/checkpoint.sh [BUILD_DIR] [OUT_DIR]
#   1. size and time of one checkpoint of a saturated dynamic run (1.0 1/s), for the default
#      specimen (50 mm, about 1,600 particles), 200 mm (about 25,000) and 500 mm (about
#      160,000) (SIZES selects), after STEPS DEM steps: the state's bytes, the wall seconds to
#      encode it and to write the file (with fsync), per checkpoint;
#   2. the overhead on the quasi-static coupled run (default specimen, 0.01 1/s, alpha_q 1,
#      2 threads): wall time with checkpoints at the default interval (60 s) and at 10 s
#      against none, medians of REPEATS runs, and the share of the wall time spent in
#      checkpoints (goal under 2 %). QS=0 skips it (it takes about 10 minutes).
# Prints one JSON line per figure, then a table.
set -euo pipefail
# shellcheck source=bench/bench_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"
bench_dirs "${1:-}" "${2:-}" checkpoint-bench
cache="$build/bench/specimens"
bench_defaults SIZES="50 200 500" STEPS=1024 REPEATS=3 QS=1
mkdir -p "$cache"
results="$out/results.jsonl"
: >"$results"

specimen() {  # size_mm -> cached CSV path (the one bench/performance.sh uses)
  local csv="$cache/seed1_${1}mm.csv"
  [[ -s "$csv" ]] || "$porodem" specimen --seed 1 --width_mm "$1" --height_mm "$1" --out "$csv" >&2
  echo "$csv"
}

# name size -> one JSON line: the run's wall time and its checkpoints' figures.
record() {
  python3 - "$out/$1.json" "$out/$1.log" "$1" "$2" >>"$results" <<'PY'
import json, sys
text = open(sys.argv[1]).read()
s = json.loads(text[text.find("{"):text.rfind("}") + 1])
c = {}
for line in open(sys.argv[2]).read().replace("\r", "\n").splitlines():
    if line.startswith("porodem run: checkpoints "):
        c = json.loads(line[len("porodem run: checkpoints "):])
n = c.get("written", 0)
print(json.dumps({"name": sys.argv[3], "size_mm": int(sys.argv[4]), "particles": s["particles"],
                  "pores": s.get("pores"), "steps": s["steps"], "wall_s": s["wall_s"],
                  "checkpoints": n, "state_mb": c.get("last_state_bytes", 0) / 1e6,
                  "encode_s": c.get("encode_s", 0) / n if n else None,
                  "write_s": c.get("write_s", 0) / n if n else None,
                  "share": (c.get("encode_s", 0) + c.get("write_s", 0)) / s["wall_s"] if n else 0.0}))
PY
}

echo "1. one checkpoint, saturated dynamic runs of $STEPS steps: $SIZES mm" >&2
strain=$(python3 -c "print(100 * 4.73e-8 * $STEPS)")
for size in $SIZES; do
  csv="$(specimen "$size")"
  rm -f "$out/size_$size.ckpt"
  # A tiny interval: a checkpoint at the first chance, then as often as the 2 % rule allows.
  "$porodem" run --specimen "$csv" --width_mm "$size" --height_mm "$size" --saturation 1.0 \
    --strain_rate_per_s 1.0 --max_strain_percent "$strain" --checkpoint "$out/size_$size.ckpt" \
    --checkpoint-interval 0.000001 --json --out "$out/size_$size.h5" >"$out/size_$size.json" 2>"$out/size_$size.log"
  rm -f "$out/size_$size.h5" "$out/size_$size.xdmf"
  record "size_$size" "$size"
done

if [[ "$QS" == 1 ]]; then
  echo "2. quasi-static coupled run, 50 mm, 2 threads: no checkpoints, every 60 s, every 10 s ($REPEATS each)" >&2
  csv="$(specimen 50)"
  for r in $(seq 1 "$REPEATS"); do
    for interval in none 60 10; do
      flags=()
      [[ "$interval" == none ]] || flags=(--checkpoint "$out/qs.ckpt" --checkpoint-interval "$interval")
      "$porodem" run --specimen "$csv" --width_mm 50 --height_mm 50 --saturation 1.0 --threads 2 \
        --strain_rate_per_s 0.01 "${flags[@]}" --json --out "$out/qs.h5" >"$out/qs_${interval}_$r.json" 2>"$out/qs_${interval}_$r.log"
      rm -f "$out/qs.h5" "$out/qs.xdmf" "$out/qs.ckpt"
      record "qs_${interval}_$r" 50
    done
  done
fi

python3 - "$results" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("| specimen | particles | pores | state (MB) | encode (s) | write with fsync (s) |")
print("| --- | --- | --- | --- | --- | --- |")
for r in rows:
    if r["name"].startswith("size_") and r["checkpoints"]:
        print(f"| {r['size_mm']} mm | {r['particles']} | {r['pores']} | {r['state_mb']:.1f} | {r['encode_s']:.3f} | {r['write_s']:.3f} |")
qs = {}
for r in rows:
    if r["name"].startswith("qs_"):
        qs.setdefault(r["name"].split("_")[1], []).append(r)
if qs:
    base = statistics.median(r["wall_s"] for r in qs["none"])
    print()
    print("| quasi-static saturated, 2 threads | wall median (s) | ratio to none | checkpoints per run | share in checkpoints | goal |")
    print("| --- | --- | --- | --- | --- | --- |")
    for k in ["none", "60", "10"]:
        if k not in qs:
            continue
        w = statistics.median(r["wall_s"] for r in qs[k])
        share = statistics.median(r["share"] for r in qs[k])
        n = statistics.median(r["checkpoints"] for r in qs[k])
        goal = "" if k == "none" else ("met" if share < 0.02 else "missed")
        print(f"| {'no checkpoints' if k == 'none' else 'every ' + k + ' s'} | {w:.1f} | {w / base:.3f} | {n:g} | {100 * share:.2f} % | {goal} |")
PY
