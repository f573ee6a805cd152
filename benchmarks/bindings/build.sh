#!/usr/bin/env bash
# Build the one kernel three ways (docs/design/native.md), then run bench.py.
# Needs: a C/C++ compiler, and `pip install cython nanobind cmake ninja numpy` in the active env.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cd "$here"
out=$(mkdir -p "${1:-build}" && cd "${1:-build}" && pwd)
inc=$(python -c "import sysconfig; print(sysconfig.get_paths()['include'])")
suf=$(python -c "import sysconfig; print(sysconfig.get_config_var('EXT_SUFFIX'))")
gcc -O2 -fPIC -shared -I"$inc" capi.c -o "$out/capi$suf"
cp cy_pure.py "$out/cyk.py"
(cd "$out" && cythonize -q -i -3 cyk.py)
cmake -S . -B "$out/cmake" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPython_EXECUTABLE="$(command -v python)" >/dev/null
cmake --build "$out/cmake" >/dev/null
cp "$out"/cmake/nbk*.so "$out/"
cp cy_pure.py "$out/cy_pure.py"
PYTHONPATH="$out" python "$here/bench.py"
