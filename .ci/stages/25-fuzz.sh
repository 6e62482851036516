# budget: 200
# libFuzzer (clang 14) under ASan + UBSan: every target in fuzz/ for 20 s,
# two at a time, from its checked-in seed corpus. The targets come from
# stage 20-asan's build (preset sanitize, build/sanitize: -O0, so fewer
# execs per second than fuzz/run's own -O2 build, for no second compile).
# Any crash, leak, broken invariant, timeout (10 s per input) or
# out-of-memory fails the stage; the reproducer lands in
# build/sanitize/artifacts/<target>/.
set -euo pipefail
tools/install-deps build fuzz
export RPRIME_FUZZ_BUILD=$PWD/build/sanitize
start=$(date +%s)
[ -f "$RPRIME_FUZZ_BUILD/build.ninja" ] || cmake --preset sanitize >/dev/null
fuzz/run build >/dev/null
echo "::: fuzz build: $(( $(date +%s) - start )) s"
RPRIME_FUZZ_JOBS=2 fuzz/run all "${RPRIME_FUZZ_SECONDS:-20}"
echo "::: fuzz stage: $(( $(date +%s) - start )) s"
