#!/bin/sh
# Runs one libFuzzer harness: first every seed once, whole (a regression run of the
# corpus, including the 100000-level nesting cases generated here), then fuzzing for
# SECONDS from those seeds.  A crash, a leak, an uncaught exception, an input taking
# more than 10 s or a sanitizer report fails; the input is saved in the current
# directory as crash-*, leak-*, timeout-* (rerun it: HARNESS FILE).
#
#   fuzz/run_fuzzer.sh HARNESS SECONDS SEED_DIR...
#
# Extra libFuzzer options may be given in WALKER_FUZZ_OPTIONS (e.g. -jobs=2 -workers=2).
set -eu
harness=$1
seconds=$2
shift 2
work=$(mktemp -d "${TMPDIR:-/tmp}/walker-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT INT TERM
mkdir "$work/corpus" "$work/generated"
# The reproduction of a stack overflow found earlier in every loader: 100000 nested arrays.
head -c 100000 /dev/zero | tr '\0' '[' > "$work/generated/nesting-100000.json"
head -c 100000 /dev/zero | tr '\0' ']' >> "$work/generated/nesting-100000.json"
# And the one of the URDF importer's XML parser (TinyXML): 100000 nested elements.
{ printf '<robot name="deep">'; head -c 100000 /dev/zero | sed 's/\x0/<a>/g'; } \
  > "$work/generated/nesting-100000.urdf"

echo "== $(basename "$harness"): every seed once"
find "$@" "$work/generated" -type f | sort > "$work/seeds.txt"
# shellcheck disable=SC2046
"$harness" -timeout=10 $(cat "$work/seeds.txt")

echo "== $(basename "$harness"): fuzzing for $seconds s"
# shellcheck disable=SC2086
"$harness" -max_total_time="$seconds" -max_len=16384 -timeout=10 -rss_limit_mb=4096 \
  -print_final_stats=1 -print_funcs=0 ${WALKER_FUZZ_OPTIONS:-} "$work/corpus" "$@" "$work/generated"
