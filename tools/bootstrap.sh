#!/usr/bin/env bash
# Installs what is missing (Debian packages, by name) and builds.
# Used by both README commands and by .ci/run.
#
#   tools/bootstrap.sh               the optimised build in build/ (everything)
#   tools/bootstrap.sh --sanitizers  also clang and its runtimes, and the sanitizer build
#                                    in build-asan/ (ASan + UBSan, the libFuzzer harnesses;
#                                    only the targets of the fast and fuzz tests: docs/dev.md)
#
# One line per phase (packages, configure, build) with its elapsed time; the whole output
# of apt-get, CMake and the compiler goes to the log (build.log, or build-asan/bootstrap.log),
# whose tail is shown if a phase fails.
set -euo pipefail
cd "$(dirname "$0")/.."

sanitizers=false
case "${1:-}" in
  "") ;;
  --sanitizers) sanitizers=true ;;
  *) echo "bootstrap: unknown option '$1' (expected --sanitizers or nothing)" >&2; exit 2 ;;
esac

# Build: cmake g++ make + the libraries.  Plots: gnuplot-nox.  The animation: libjs-three
# (three.js, inlined into every page) and chromium (its headless test).  The Slurm test:
# slurm-wlm (slurmctld, slurmd and the client commands; it pulls in munge, which the test's
# auth/none set-up does not start).  The browser and Slurm tests' scripts: python3.
# The Python module and its tests: python3-dev, pybind11-dev, python3-numpy, python3-pytest.
# The sanitizer build: clang and its runtimes.  walker-mujoco-bench (benchmarks/, optional:
# built when found): libmujoco-dev.  The coverage of the law core (tools/coverage.sh): gcovr.
# walker falsify's search: libnlopt-cxx-dev (NLopt's C++ interface).
packages=(cmake g++ make libsimbody-dev libeigen3-dev libboost-test-dev nlohmann-json3-dev
          libcli11-dev liburdfdom-dev libnlopt-cxx-dev libbenchmark-dev gnuplot-nox libjs-three
          chromium slurm-wlm python3 python3-dev pybind11-dev python3-numpy python3-pytest
          libmujoco-dev gcovr)
if $sanitizers; then packages+=(clang libclang-rt-14-dev); fi
build=build
log=build.log
if $sanitizers; then
  build=build-asan
  mkdir -p "$build"
  log=$build/bootstrap.log
fi
: > "$log"

phase_start=0
phase() {  # phase NAME: starts a phase's line
  printf 'bootstrap: %s ... ' "$1"
  phase_start=$(date +%s)
}
phase_done() {  # phase_done [TEXT]: ends it with the elapsed time
  echo "${1:-done} ($(( $(date +%s) - phase_start )) s)"
}
fail() {
  echo "FAILED ($(( $(date +%s) - phase_start )) s); the last lines of $log:"
  tail -n 40 "$log"
  exit 1
}

phase packages
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  {
    echo "### apt-get install ${missing[*]}"
    $SUDO apt-get update &&
      DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
  } >> "$log" 2>&1 || fail
  phase_done "installed ${missing[*]}"
else
  phase_done "all ${#packages[@]} present"
fi

if $sanitizers; then
  phase "configure $build (clang, ASan + UBSan, fuzzers)"
  { echo "### cmake -S . -B $build"
    CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DWALKER_SANITIZE=ON \
      -DWALKER_BUILD_FUZZERS=ON; } >> "$log" 2>&1 || fail
  phase_done
  phase "build $build: the fast tests and the fuzzers ($(nproc) jobs)"
  { echo "### cmake --build $build"
    cmake --build "$build" -j"$(nproc)" --target walker_fast_tests walker_fuzzers; } >> "$log" 2>&1 || fail
  phase_done
  echo "bootstrap: built the sanitizer build into $build/ (log: $log)"
  exit 0
fi

phase configure
{ echo "### cmake -S . -B build"; cmake -S . -B build -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}"; } \
  >> "$log" 2>&1 || fail
phase_done

phase "build ($(nproc) jobs)"
{ echo "### cmake --build build"; cmake --build build -j"$(nproc)"; } >> "$log" 2>&1 || fail
phase_done
echo "bootstrap: built into build/ (log: $log)"
