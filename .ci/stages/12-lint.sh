# budget: 380
# Static analysis (issue 8): tools/lint runs clang-tidy (.clang-tidy and
# the per-area files in tests/, bench/, fuzz/, targets/host/,
# targets/cortex-m/) and cppcheck (tools/cppcheck-suppressions.txt) over
# every C/C++ file of the tree: host code, tests, benchmarks and fuzz
# targets through a configure-only build's compile database, bare-metal
# code through a Cortex-M4F one. Any finding fails. Measured whole-tree
# run: 304 s wall on 2 cores at load 1-2, 586 s CPU (531 user + 55 sys)
# (docs/RELIABILITY.md, "Static analysis"); budget = that + 25%.
set -euo pipefail
tools/install-deps build cross lint
start=$(date +%s)
tools/lint -j"$(nproc)"
echo "::: lint: clean in $(( $(date +%s) - start )) s"
