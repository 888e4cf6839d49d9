#!/bin/sh
# Installs what is missing, builds flotsam and its tests, and runs the whole test suite; then builds it
# again under AddressSanitizer and UndefinedBehaviorSanitizer and runs the suite's shorter tests (a run
# with bodies and contacts among them) under them (the sanitize preset; docs/reliability.md).
set -eu
cd "$(dirname "$0")/.."
tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
ctest --preset release
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize
ctest --preset sanitize
