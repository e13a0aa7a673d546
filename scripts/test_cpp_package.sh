#!/usr/bin/env bash
# The C++ package as a user gets it: install a built tree into a temporary prefix, check the
# installed headers (self-contained, no nanoflann, no internal helpers), build examples/cpp
# against the package (shared and static library) and run it on a real map, checking its path
# with scripts/check_plan_output.py.
# usage: bash scripts/test_cpp_package.sh [BUILD_DIR]   (default build/tests, already built)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build/tests}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
PREFIX=$WORK/prefix
cmake --install "$BUILD" --prefix "$PREFIX" >/dev/null
INC=$PREFIX/include/ltlplan
test -f "$PREFIX/lib/cmake/ltlplan/ltlplanConfig.cmake"
test -f "$PREFIX/lib/cmake/ltlplan/ltlplanConfigVersion.cmake"
test -x "$PREFIX/bin/ltlplan-run"
ls "$PREFIX"/lib/libltlplan.so.* "$PREFIX/lib/libltlplan.a" >/dev/null
for internal in json_formats.hpp json_util.hpp json_io.hpp; do
  if [ -e "$INC/$internal" ]; then echo "test_cpp_package: internal header $internal installed" >&2; exit 1; fi
done
if grep -rnE "#include *[<\"](nanoflann|fcl/|nlohmann/)|nanoflann::|nlohmann::" "$INC"; then
  echo "test_cpp_package: an installed header uses nanoflann, FCL or nlohmann-json" >&2; exit 1
fi
# Every installed header compiles on its own with only Eigen besides.
for h in $(cd "$PREFIX/include" && find ltlplan -name '*.hpp' | sort); do
  echo "#include <$h>" | c++ -std=c++17 -fsyntax-only -Wall -Wextra -Werror -I"$PREFIX/include" \
    -I/usr/include/eigen3 -x c++ - || { echo "test_cpp_package: $h does not compile alone" >&2; exit 1; }
done
for kind in shared static; do
  lib=ltlplan::ltlplan
  [ "$kind" = static ] && lib=ltlplan::ltlplan_static
  cmake -S examples/cpp -B "$WORK/example-$kind" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$PREFIX" \
    -DLTLPLAN_EXAMPLE_LIBRARY="$lib" >/dev/null
  cmake --build "$WORK/example-$kind" >/dev/null
done
# The shared build really uses the installed shared library.
ldd "$WORK/example-shared/plan_task" | grep -q "$PREFIX/lib/libltlplan.so"
ldd "$WORK/example-static/plan_task" | { ! grep -q libltlplan; }
for kind in shared static; do
  exe=$WORK/example-$kind/plan_task
  # A task as an HOA automaton (the project's own writer) and as a DFA table; another seed.
  "$exe" examples/paper.json examples/paper_sequential.hoa >"$WORK/hoa.txt"
  python3 scripts/check_plan_output.py examples/paper.json examples/paper_sequential.dfa.json "$WORK/hoa.txt"
  "$exe" examples/paper.json examples/paper_sequential.dfa.json --seed 7 --planner prm >"$WORK/dfa.txt"
  python3 scripts/check_plan_output.py examples/paper.json examples/paper_sequential.dfa.json "$WORK/dfa.txt"
done
# Errors: bad input exits 2, a missing file 4.
set +e
"$WORK/example-shared/plan_task" examples/paper.json tests/data/bad/malformed.hoa >/dev/null 2>"$WORK/err.txt"; rc_bad=$?
"$WORK/example-shared/plan_task" examples/paper.json "$WORK/missing.hoa" >/dev/null 2>"$WORK/err2.txt"; rc_io=$?
set -e
if [ "$rc_bad" -ne 2 ] || ! grep -q "out of range" "$WORK/err.txt"; then
  echo "test_cpp_package: malformed HOA: exit status $rc_bad, $(cat "$WORK/err.txt")" >&2; exit 1
fi
if [ "$rc_io" -ne 4 ] || ! grep -q "I/O error" "$WORK/err2.txt"; then
  echo "test_cpp_package: missing file: exit status $rc_io, $(cat "$WORK/err2.txt")" >&2; exit 1
fi
echo "test_cpp_package: installed package, headers and examples/cpp OK"
