# budget: 840
# Static analysis: tools/lint runs clang-tidy (.clang-tidy and
# the per-area files in tests/, bench/, fuzz/, targets/host/,
# targets/cortex-m/) and cppcheck (tools/cppcheck-suppressions.txt):
# host code, benchmarks and fuzz targets through a configure-only build's
# compile database, bare-metal code through a Cortex-M4F one. clang-tidy
# checks every non-test file; the test code (tests/, */tests/: 76 files,
# 243 s of the 565 s clang-tidy CPU, most of it Catch2) gets cppcheck here
# and clang-tidy from a whole-tree `tools/lint` by hand. Any finding fails.
# Cold, on a 2-core machine, clang-tidy takes about 700-900 s CPU and
# cppcheck 45 s wall; a file whose clean result is cached (tools/lint's
# docstring: the key covers its preprocessed text and flags) is skipped.
set -euo pipefail
tools/install-deps build cross lint bench  # bench/ is linted too (fuzzylite headers)
start=$(date +%s)
tools/lint -j"$(nproc)" --tidy-skip-tests --times
echo "::: lint: clean in $(( $(date +%s) - start )) s"
