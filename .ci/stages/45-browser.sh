# budget: 300
# The view in a real browser (ctest -L browser, tests/view/browser_test.py):
# headless Chromium driven by Selenium against rprime-sim --view (world,
# robot, motion and sonar against the stream; the disconnected banner and
# the reconnection) and rprime train --view --realtime, and a replay of a
# run folder with rprime view. Installs the browser group (~100 MB, about
# 40 s on a fresh machine); the four tests take about 60 s, one browser at a
# time. RPRIME_BROWSER_REQUIRED=1: a missing browser fails instead of
# skipping. Reuses the dev build tree of stage 10.
set -euo pipefail
tools/install-deps build browser
[ -f build/dev/build.ninja ] || cmake --preset dev >/dev/null
cmake --build build/dev --target rprime-sim rprime
export RPRIME_BROWSER_REQUIRED=1
ctest --test-dir build/dev -L browser --output-on-failure
