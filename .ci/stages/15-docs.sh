# budget: 60
# API documentation: doxygen over the public headers (Doxyfile)
# with warnings as errors, so an undocumented public class, function,
# member or enum value fails CI. First a self-check that the same settings
# do fail on an undocumented declaration (no false pass).
set -euo pipefail
tools/install-deps docs

probe=$(mktemp -d /tmp/rprime-doxy.XXXXXX)
trap 'rm -rf "$probe"' EXIT
mkdir -p "$probe/include/rprime/probe"
printf '// A probe header.\n#pragma once\n\nnamespace rprime::probe {\n\n// Documented.\nstruct documented {\n  int a = 0;  // documented too\n};\n\nstruct undocumented {\n  int b = 0;\n};\n\nint undocumented_function();\n\n}  // namespace rprime::probe\n' \
  >"$probe/include/rprime/probe/probe.hpp"
if (cat Doxyfile; echo "INPUT = $probe/include/rprime"; echo "OUTPUT_DIRECTORY = $probe/out") \
     | doxygen - >"$probe/log" 2>&1; then
  echo "15-docs: doxygen passed a header with an undocumented struct" >&2; cat "$probe/log" >&2; exit 1
fi
grep -q "undocumented is not documented" "$probe/log" && grep -q "undocumented_function() (function)" "$probe/log" || { echo "15-docs: probe failed for another reason:" >&2; cat "$probe/log" >&2; exit 1; }

# No session or issue numbers anywhere in the tree (history lives in git
# and CHANGELOG.md), with a self-check that a hit does fail the check.
printf 'as decided in %s 9\n' issue >"$probe/history.txt"
if tools/check-history-words "$probe/history.txt" >/dev/null 2>&1; then
  echo "15-docs: tools/check-history-words passed a file naming an issue number" >&2; exit 1
fi
tools/check-history-words

version=$(sed -n 's/^project(rprime VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)
grep -q "^PROJECT_NUMBER *= *$version\$" Doxyfile || { echo "15-docs: Doxyfile PROJECT_NUMBER is not $version" >&2; exit 1; }

# Every public header tree is in the Doxyfile's INPUT (a new area cannot
# slip out of the documentation).
/usr/bin/python3 - <<'PY'
import pathlib, re, sys
text = re.sub(r"\\\n", " ", pathlib.Path("Doxyfile").read_text())
inputs = set(re.search(r"^INPUT\s*=(.*)$", text, re.M).group(1).split())
trees = {str(p) for p in pathlib.Path(".").glob("*/**/include/rprime")
         if p.parts[0] not in ("build", "examples")} | {str(p) for p in pathlib.Path(".").glob("*/include/rprime")}
missing = sorted(trees - inputs)
for m in missing:
    print(f"15-docs: {m} is not in the Doxyfile's INPUT", file=sys.stderr)
sys.exit(1 if missing else 0)
PY

rm -rf build/docs
start=$(date +%s)
doxygen Doxyfile
test -s build/docs/html/index.html
echo "::: doxygen: $(find build/docs/html -name '*.html' | wc -l) pages, no warnings, $(( $(date +%s) - start )) s"
