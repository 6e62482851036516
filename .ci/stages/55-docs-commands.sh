# budget: 240
# The commands of README.md and docs/GUIDE.md, as a reader types them:
# tools/check-docs-commands runs every fenced sh block not marked
# `<!-- docs-check: skip: REASON -->` from the repository root, against
# the release build of stage 50 (which builds only `rprime`: the programs
# the guide also calls are built first, so the check times commands, not
# compiles). The same build compiles every benchmark (rprime_benches, not
# run: bench/run does that on demand), CI's only build of bench/. First a
# self-check that a failing block does fail it.
set -euo pipefail
tools/install-deps build
start=$(date +%s)
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)" --target rprime rprime-sim rprime-linux
echo "::: docs-commands: programs built in $(( $(date +%s) - start )) s"
start=$(date +%s)
cmake --build --preset release -j"$(nproc)" --target rprime_benches
echo "::: docs-commands: benchmarks built in $(( $(date +%s) - start )) s"

probe=$(mktemp -d /tmp/rprime-docs-probe.XXXXXX)
trap 'rm -rf "$probe"' EXIT
printf '# probe\n\n```sh\ntrue\nfalse\n```\n' >"$probe/probe.md"
if tools/check-docs-commands "$probe/probe.md" >"$probe/log" 2>&1; then
  echo "55-docs-commands: a block with a failing command passed" >&2; cat "$probe/log" >&2; exit 1
fi
grep -q "probe.md:3: FAILED" "$probe/log" && grep -q "at $probe/probe.md:5 (false)" "$probe/log" \
  || { echo "55-docs-commands: the probe failed for another reason:" >&2; cat "$probe/log" >&2; exit 1; }

start=$(date +%s)
tools/check-docs-commands
echo "::: docs-commands: README.md and docs/GUIDE.md in $(( $(date +%s) - start )) s"
