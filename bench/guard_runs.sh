# Sourced by the guard scripts (fluid_scheme_guard.sh, density_scaling_guard.sh), with
# `build` and `out` set: a private copy of the binary, so that a rebuild during the runs
# changes nothing, and `run NAME FLAGS...`, which keeps OUT/NAME.{json,h5,log} and skips a
# run whose JSON exists, so that a guard resumes.
bin="$out/porodem"
# Copied beside and renamed over, so that a run still using the old copy keeps it.
cp "$build/porodem" "$bin.new" && mv "$bin.new" "$bin"

run() {  # name, flags...
  local name="$1"; shift
  [[ -s "$out/$name.json" ]] && return 0
  "$bin" run "$@" --json --out "$out/$name.h5" >"$out/$name.json.part" 2>"$out/$name.log" &&
    mv "$out/$name.json.part" "$out/$name.json"
}
export -f run; export bin out
