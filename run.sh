#!/usr/bin/env bash
# Heritage's front door. Two commands:
#   ./run.sh demo   install what is missing, build the Release heritage binary, run the main job
#   ./run.sh test   install what is missing, build the ASan+UBSan preset, run ctest,
#                   then build the fuzz preset and run each fuzz target for 30 s
set -euo pipefail
cd "$(dirname "$0")"

usage() { echo "usage: ./run.sh demo|test" >&2; exit 2; }

install_packages() {
  local missing=()
  while read -r pkg; do
    [[ -z "$pkg" || "$pkg" == \#* ]] && continue
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done < packages.txt
  ((${#missing[@]} == 0)) && return 0
  echo "run.sh: installing ${#missing[@]} Debian packages: ${missing[*]}"
  local sudo=()
  [[ $(id -u) -ne 0 ]] && sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

build() {  # $1 = preset, then the targets to build (default: all)
  local preset=$1; shift
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$(nproc)" ${1:+--target "$@"}
}

cmd=${1:-}
case "$cmd" in
  demo)
    install_packages
    build release heritage   # only what the demo runs: no tests, no benchmarks
    exec ./scripts/demo.sh build/release/heritage
    ;;
  test)
    install_packages
    build asan
    # GL tests need a display: run the whole suite under one Xvfb server.
    if [[ -z "${DISPLAY:-}" ]]; then
      xvfb-run -a -s "-screen 0 1280x1024x24" ctest --preset asan -j "$(nproc)"
    else
      ctest --preset asan -j "$(nproc)"
    fi
    # Then the parsers' fuzz targets (clang + libFuzzer), 30 s each: fuzz/README.md.
    exec ./scripts/fuzz.sh --ci 30
    ;;
  *) usage ;;
esac
