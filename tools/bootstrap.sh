#!/usr/bin/env bash
# Installs what is missing (Debian packages, by name) and builds into build/.
# Used by both README commands and by .ci/run.
#
#   tools/bootstrap.sh               the optimised build in build/ (everything)
#   tools/bootstrap.sh --sanitizers  also clang and its runtimes, and the sanitizer build
#                                    in build-asan/ (ASan + UBSan, the libFuzzer harnesses;
#                                    only the targets of the fast and fuzz tests: docs/dev.md)
set -euo pipefail
cd "$(dirname "$0")/.."

sanitizers=false
case "${1:-}" in
  "") ;;
  --sanitizers) sanitizers=true ;;
  *) echo "bootstrap: unknown option '$1' (expected --sanitizers or nothing)" >&2; exit 2 ;;
esac

packages=(cmake g++ make libsimbody-dev libeigen3-dev libboost-test-dev nlohmann-json3-dev
          libcli11-dev liburdfdom-dev libbenchmark-dev gnuplot-nox)
if $sanitizers; then packages+=(clang libclang-rt-14-dev); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if $sanitizers; then
  mkdir -p build-asan
  log=build-asan/bootstrap.log
  CC=clang CXX=clang++ cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DWALKER_SANITIZE=ON \
    -DWALKER_BUILD_FUZZERS=ON > "$log" 2>&1 || { cat "$log"; exit 1; }
  cmake --build build-asan -j"$(nproc)" --target walker_fast_tests walker_fuzzers >> "$log" 2>&1 ||
    { tail -n 60 "$log"; exit 1; }
  echo "bootstrap: built the sanitizer build into build-asan/ (log: $log)"
  exit 0
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"$(nproc)" >> build.log 2>&1 || { tail -n 60 build.log; exit 1; }
echo "bootstrap: built into build/ (log: build.log)"
