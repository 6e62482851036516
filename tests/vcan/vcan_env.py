"""What the vcan peers (interop.py, peer_robot.py) share: the interface,
the skip-or-fail rule, a raw AF_CAN socket, the check that prints and the
run of one named test in a scratch folder.

A test exits 77 (ctest's skip) when this kernel has no CAN or the
interface is missing; with RPRIME_VCAN_REQUIRED=1 (the CI VM) that is a
failure instead.
"""
import os
import socket
import sys
import tempfile

IFACE = os.environ.get('RPRIME_VCAN_IFACE', 'vcan0')


def skip_or_fail(why):
    if os.environ.get('RPRIME_VCAN_REQUIRED') == '1':
        print(f'FAIL: vcan required but unavailable: {why}')
        sys.exit(1)
    print(f'SKIP: {why}. On a machine without CAN run: tests/vcan/run-in-vm -- ctest -L vcan')
    sys.exit(77)


def raw_socket():
    """A raw CAN socket bound to IFACE; skips (or fails) the test without one."""
    try:
        s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    except OSError as e:
        skip_or_fail(f'this kernel has no CAN support ({e})')
    try:
        s.bind((IFACE,))
    except OSError as e:
        s.close()
        skip_or_fail(f'{IFACE}: no such CAN interface ({e})')
    return s


def check(cond, what):
    """Raises AssertionError(what) unless cond; prints 'ok: what' otherwise."""
    if not cond:
        raise AssertionError(what)
    print(f'ok: {what}')


def run_test(test, args, prefix, program, log_name, log_tail=None):
    """Runs test(args, work) in a new scratch folder `work`. A failed check:
    prints FAIL, then the program's log (work/log_name; its last log_tail
    characters if given) and returns 1. Returns 0 when test returns."""
    with tempfile.TemporaryDirectory(prefix=prefix) as work:
        try:
            test(args, work)
        except AssertionError as e:
            print(f'FAIL: {e}')
            log = os.path.join(work, log_name)
            if os.path.exists(log):
                print(f'--- {program} output ---')
                with open(log) as f:
                    text = f.read()
                print(text if log_tail is None else text[-log_tail:])
            return 1
    return 0
