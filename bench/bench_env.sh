# shellcheck shell=bash
# The bench scripts' shared preamble: where the checkout is and where the build is.
# Sourced by every bench/*.sh script right after its `set -...` line
# (`source "$(dirname "${BASH_SOURCE[0]}")/bench_env.sh"`); the guard scripts then source
# guard_runs.sh as well. It sets
#   root                  the checkout (the folder above bench/);
# and provides
#   bench_build [DIR]     build = DIR (a script's BUILD_DIR argument) or, when it is empty,
#                         $root/build; porodem = $build/porodem; then bench_check_porodem;
#   bench_dirs DIR OUT [NAME]  bench_build DIR, then out = OUT (a script's OUT_DIR argument)
#                         or, when it is empty, $build/NAME; creates it;
#   bench_check_porodem   exits 2 with "missing $porodem: cmake --build $build --target
#                         porodem" unless $porodem is executable ($build defaults to its folder);
#   bench_defaults NAME=VALUE...  each NAME keeps its value from the environment or, when it
#                         is unset or empty, takes VALUE (a script's documented defaults).
# Each script keeps its own arguments, defaults and environment variables; this file reads
# none of them.
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

bench_check_porodem() {
  [[ -x "$porodem" ]] && return 0
  echo "missing $porodem: cmake --build ${build:-$(dirname "$porodem")} --target porodem" >&2
  exit 2
}

bench_build() {  # [BUILD_DIR]
  build="${1:-$root/build}"
  porodem="$build/porodem"
  bench_check_porodem
}

bench_dirs() {  # [BUILD_DIR] [OUT_DIR] [NAME: the default OUT_DIR, under BUILD_DIR]
  bench_build "${1:-}"
  out="${2:-$build/${3:-}}"
  mkdir -p "$out"
}

bench_defaults() {  # NAME=VALUE...
  local setting name
  for setting in "$@"; do
    name="${setting%%=*}"
    [[ -n "${!name:-}" ]] || printf -v "$name" '%s' "${setting#*=}"
  done
}
