#!/usr/bin/env bash
# The test command (README, and what CI runs): set up a fresh Debian 12 machine, build with
# warnings as errors, check that every C and C++ source is formatted (scripts/check_format.sh) and no function outside tests/ is over 80 lines but those listed (scripts/check_function_length.sh), check that every library and test tier the README names is there
# (scripts/check_parts.sh), run the whole ctest suite, then the unit tests again under
# AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/check_format.sh
./scripts/check_function_length.sh
cmake --preset ci-release
cmake --build --preset ci-release
./scripts/check_parts.sh build/release
ctest --preset ci-release
cmake --preset ci-asan
cmake --build --preset ci-asan
ctest --preset ci-asan-unit
echo "test.sh: all tests passed"
