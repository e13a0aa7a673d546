#!/usr/bin/env bash
# Regenerate the type stubs of the compiled core, python/ltlplan/_core.pyi, with
# pybind11-stubgen. Run it after changing the bindings (bindings/*.cpp) and commit the
# result; tests/python/test_stubs.py fails while the checked-in file is out of date.
#
#   bash scripts/gen_stubs.sh            # writes python/ltlplan/_core.pyi
#   bash scripts/gen_stubs.sh OUT_DIR    # writes OUT_DIR/ltlplan/_core.pyi instead
#
# The extension is imported from python/ (the source tree, where the development
# build links it) when it is there, else from the installed package.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-.venv/bin/python}
out=${1:-python}
if compgen -G "python/ltlplan/_core*.so" >/dev/null; then
  export PYTHONPATH="python${PYTHONPATH:+:$PYTHONPATH}"
fi
"$PYTHON" -m pybind11_stubgen ltlplan._core --exit-code -o "$out"
echo "gen_stubs: wrote $out/ltlplan/_core.pyi"
