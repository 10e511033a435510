#!/usr/bin/env bash
# Line and branch coverage of the law core (controller/ and controller/simbody/) by the ci
# suite (docs/dev.md, "Coverage"):
#
#   tools/coverage.sh [--whole] [WALKER VERIFY OPTIONS...]
#
# configures build/ with -DWALKER_COVERAGE=ON (the build's other options kept) and builds
# its target walker-cov: `walker` with the law core's sources compiled again with gcov
# instrumentation (-O1), linked with the build's other objects (so only the core is
# compiled again, and the simulations run at full speed).  Then it runs
# `walker-cov verify` on the ci suite cut to one trial per family, experiment and
# convergence setting and 2 x 2 gain maps (--whole: the ci suite itself; any other options
# given are passed on, e.g. --laws eq36) and
# reports with gcovr (tools/coverage_report.py): each file's figures, and every line of
# controller/laws.cpp and controller/pss.cpp with a branch never taken, with its reason from
# tools/coverage-reasons.txt.  Exit status 1 if the suite failed, a figure fell below
# tools/coverage-floor.txt, or an unreached branch has no reason; 2 on a setup error.
# Needs gcc and Debian's gcovr (tools/bootstrap.sh installs it).  Output: build/coverage/
# (gcovr's JSON and text reports, the suite's verify-out, the logs).
set -uo pipefail
cd "$(dirname "$0")/.."
dir=build
out=$dir/coverage
objects=$dir/controller/CMakeFiles/walker_core_cov.dir
mkdir -p "$out"
log=$out/build.log
t0=$(date +%s)

command -v gcovr > /dev/null || { echo "coverage: gcovr not found (apt-get install gcovr)" >&2; exit 2; }
if ! { { grep -qs "^WALKER_COVERAGE:BOOL=ON" "$dir/CMakeCache.txt" || cmake -S . -B "$dir" -DWALKER_COVERAGE=ON; } &&
       cmake --build "$dir" -j"$(nproc)" --target walker_cov; } > "$log" 2>&1; then
  echo "coverage: the build of walker-cov in $dir failed; the last lines of $log:" >&2
  tail -n 30 "$log" >&2
  exit 2
fi
t1=$(date +%s)
echo "coverage: built $dir/bin/walker-cov ($((t1 - t0)) s)"

# The cut (the default): the ci suite with one trial per family, experiment and convergence
# setting, and each gain map on the corners of its grid (2 x 2), which reaches nothing the
# whole suite does not (docs/dev.md, "Coverage"); --whole runs the ci suite itself.
suite_arg=ci
if [ "${1:-}" = --whole ]; then
  shift
else
  suite_arg=$out/ci-cut.json
  if ! /usr/bin/python3 - verification/suites/ci.json "$suite_arg" <<'CUT'
import json, sys
s = json.load(open(sys.argv[1]))
s["name"] = "ci-cut"
for f in s["families"]:
    f["trials"] = min(f["trials"], 1)
for e in s.get("experiments", []):
    e["trials"] = 1
if s.get("convergence"):
    s["convergence"]["trials"] = 1
for m in s.get("maps", []):
    for axis in ("kp", "kd"):
        m[axis] = [m[axis][0], m[axis][1], 2]
json.dump(s, open(sys.argv[2], "w"), indent=1)
CUT
  then
    echo "coverage: could not cut the ci suite (verification/suites/ci.json)" >&2
    exit 2
  fi
fi
find "$objects" -name '*.gcda' -delete
"$dir/bin/walker-cov" verify --suite "$suite_arg" --quiet --out "$out/verify-out" "$@" > "$out/verify.log" 2>&1
suite=$?
t2=$(date +%s)
echo "coverage: walker verify --suite $suite_arg $* exited $suite ($((t2 - t1)) s; $out/verify.log)"
[ $suite -eq 0 ] || tail -n 30 "$out/verify.log"

if ! gcovr --root . --object-directory "$objects" --filter 'controller/' \
       --exclude-throw-branches --exclude-unreachable-branches \
       --json "$out/coverage.json" --txt "$out/coverage.txt" "$objects" > "$out/gcovr.log" 2>&1; then
  echo "coverage: gcovr failed:" >&2
  cat "$out/gcovr.log" >&2
  exit 2
fi
/usr/bin/python3 tools/coverage_report.py "$out/coverage.json" tools/coverage-floor.txt \
  tools/coverage-reasons.txt
report=$?
[ $report -eq 2 ] && exit 2
echo "coverage: $(( $(date +%s) - t0 )) s in all"
[ $suite -eq 0 ] && [ $report -eq 0 ]
