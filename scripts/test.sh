#!/usr/bin/env bash
# test.sh: install what is missing, build, check formatting and run the whole suite.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
# every C++ file follows .clang-format
unformatted=$(git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run -Werror 2>&1 | grep -c 'error:' || true)
if [ "$unformatted" != 0 ]; then
  git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run -Werror 2>&1 | grep 'error:' | head -n 20
  echo "test.sh: $unformatted formatting differences (run clang-format -i)" >&2
  exit 1
fi
# the suite, then the main job once so a broken first command is caught
(cd build && ctest --output-on-failure -j"$(nproc 2>/dev/null || echo 2)")
./build/bin/hapto run --duration 1 --force --out build/main-job >/dev/null
echo "test.sh: main job ok"
