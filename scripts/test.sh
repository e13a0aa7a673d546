#!/usr/bin/env bash
# Set up, then run every test: the GoogleTest suite (ctest) and pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# Static checks of the Python package: types (mypy; settings in pyproject.toml) and the
# import layers and cycles (import-linter; contracts in .importlinter), on the source tree.
.venv/bin/python -m mypy
PYTHONPATH=python .venv/bin/lint-imports --no-cache
JOBS=$(nproc 2>/dev/null || echo 2)
# The C++ suite runs with the optional OMPL backend built in (its tests skip without it).
cmake -S . -B build/tests -DCMAKE_BUILD_TYPE=Release -DLTLPLAN_BUILD_TESTS=ON -DLTLPLAN_WERROR=ON -DLTLPLAN_WITH_OMPL=ON
cmake --build build/tests -j"$JOBS"
ctest --test-dir build/tests --output-on-failure -j"$JOBS"
# The C++ package: installed into a temporary prefix, examples/cpp built against it and run.
bash scripts/test_cpp_package.sh build/tests
# The C++ API reference (docs/Doxyfile: warnings are errors).
mkdir -p build/docs/cpp && doxygen docs/Doxyfile
# The C++ suite again under AddressSanitizer + UndefinedBehaviorSanitizer (leaks included).
cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLTLPLAN_BUILD_TESTS=ON -DLTLPLAN_SANITIZE=ON
cmake --build build/asan -j"$JOBS"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir build/asan --output-on-failure -j"$JOBS"
.venv/bin/python -m pytest tests/python -q
# A bounded fuzzing session: libFuzzer on the config loader (about a minute), hypothesis.
FUZZ_SECONDS=60 bash scripts/fuzz.sh
