# Shared by the shell tests of tests/cli; sourced, never run:
#   . "$(dirname "$0")/lib.sh" NAME
# Sets `work`, a fresh directory /tmp/rprime-NAME.XXXXXX removed at exit,
# and `simpid`, empty: a test that starts rprime-sim puts its pid there, and
# the exit handler resumes (SIGCONT) and ends it.
#   fail MSG         prints "FAIL: MSG" and every $work/*.log, exits 1
#   ok MSG           prints "ok: MSG"
#   wait_for F PAT   waits up to 15 s for PAT in file F, else fails
work=$(mktemp -d "/tmp/rprime-$1.XXXXXX")
simpid=
cleanup() {
  [ -n "$simpid" ] && { kill -CONT "$simpid" 2>/dev/null; kill "$simpid" 2>/dev/null; }
  wait 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for f in "$work"/*.log; do [ -e "$f" ] && { echo "--- $f ---"; cat "$f"; }; done
  exit 1
}
ok() { echo "ok: $*"; }
wait_for() {
  for _ in $(seq 150); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done
  fail "no '$2' in $1"
}
