# budget: 420
# libFuzzer (clang 14) under ASan + UBSan: every target in fuzz/ for 20 s,
# two at a time, from its checked-in seed corpus. Any crash, leak, broken
# invariant, timeout (10 s per input) or out-of-memory fails the stage;
# the reproducer lands in build/fuzz/artifacts/<target>/. Measured 314 s
# at 25 s per target on the loaded shared machine (build 142 s); 20 s keeps
# it inside the budget.
set -euo pipefail
tools/install-deps build fuzz
start=$(date +%s)
fuzz/run build >/dev/null
echo "::: fuzz build: $(( $(date +%s) - start )) s"
RPRIME_FUZZ_JOBS=2 fuzz/run all "${RPRIME_FUZZ_SECONDS:-20}"
echo "::: fuzz stage: $(( $(date +%s) - start )) s"
