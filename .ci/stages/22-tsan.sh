# budget: 480
# ThreadSanitizer: wherever rprime runs threads, they run under TSan too.
# Threads in rprime: the experiment's worker pool (rprime experiment
# --jobs), the interrupt flag its workers poll while a signal handler or
# another thread sets it, and the live view (--view): the HTTP server's
# threads reading the single-slot publisher the stepping thread writes.
# Builds only their tests (preset tsan, -O1: rprime_host, rprime_sim_view
# and what they link) and runs ctest -L 'threads|view'
# (tests/persist/threads_test.cpp: the pool on 1 and 3 threads, an
# interrupt from another thread; tests/view: the publisher under a writer
# and two readers, the server with 20 streams and a browser that never
# reads). A report fails the stage (TSAN_OPTIONS halt_on_error=1 in
# the test preset). The PTY/TCP/CAN serving loops themselves are
# single-threaded.
set -euo pipefail
tools/install-deps build
cmake --preset tsan >/dev/null
cmake --build --preset tsan -j"$(nproc)" --target persist_threads_test view_test
ctest --preset tsan -L 'threads|view'
