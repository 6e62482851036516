# budget: 300
# Static analysis (issue 8): tools/lint runs clang-tidy (.clang-tidy) and
# cppcheck (tools/cppcheck-suppressions.txt) over every C/C++ file of the
# tree: host code and tests through a configure-only build's compile
# database, bare-metal code through a Cortex-M4F one. Any finding fails.
# PENDING (not in .ci/stages/ yet): the tree still has findings, and the
# whole-tree run costs ~1000 s CPU (~510 s on 2 cores), over this budget;
# see docs/RELIABILITY.md, "Static analysis". Move it to .ci/stages/ when
# `tools/lint` exits 0 within the budget.
set -euo pipefail
tools/install-deps build cross lint
start=$(date +%s)
tools/lint -j"$(nproc)"
echo "::: lint: clean in $(( $(date +%s) - start )) s"
