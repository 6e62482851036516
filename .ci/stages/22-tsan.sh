# budget: 180
# ThreadSanitizer: wherever rprime runs threads, they run under TSan too.
# Threads in rprime: the experiment's worker pool (rprime experiment
# --jobs) and the interrupt flag its workers poll while a signal handler
# or another thread sets it. Builds only their test (preset tsan, -O1:
# rprime_host and what it links) and runs ctest -L threads
# (tests/persist/threads_test.cpp: the pool on 1 and 3 threads, an
# interrupt from another thread). A report fails the stage
# (TSAN_OPTIONS halt_on_error=1 in the test preset). The PTY/TCP/CAN
# simulator servers are single-threaded processes: nothing for TSan there.
set -euo pipefail
tools/install-deps build
cmake --preset tsan >/dev/null
cmake --build --preset tsan -j"$(nproc)" --target persist_threads_test
ctest --preset tsan -L threads
