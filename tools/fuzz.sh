#!/bin/sh
# Fuzzes the scene loader with libFuzzer for a bounded time: builds the `fuzz` preset (clang, with
# AddressSanitizer and UndefinedBehaviorSanitizer), seeds the corpus with the shipped scenes, and keeps
# any input that crashes, hangs or trips a sanitizer in fuzz-findings/ (docs/reliability.md).
#   tools/fuzz.sh [SECONDS]      default 600
set -eu
cd "$(dirname "$0")/.."
seconds=${1:-600}
missing=""
for p in clang libomp-dev libclang-rt-14-dev; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
[ -z "$missing" ] || apt-get install -y --no-install-recommends $missing
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
mkdir -p build-fuzz/corpus fuzz-findings
cp scenes/*.yaml scenes/stability/*.yaml tests/data/*.yaml tests/data/fuzz/* build-fuzz/corpus/ 2>/dev/null || true
# the scene files' keys as a dictionary: the mutations get past the key checks sooner
grep -ohE '^ *[a-z_]+:' scenes/*.yaml scenes/*/*.yaml | tr -d ' :' | sort -u | sed 's/.*/"&:"/' > build-fuzz/scene.dict
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  build-fuzz/tests/fuzz/scene_loader_fuzzer build-fuzz/corpus -dict=build-fuzz/scene.dict \
  -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -artifact_prefix=fuzz-findings/ -print_final_stats=1
