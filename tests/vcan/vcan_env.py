"""What the vcan peers (interop.py, peer_robot.py) share: the interface,
the skip-or-fail rule, a raw AF_CAN socket and the check that prints.

A test exits 77 (ctest's skip) when this kernel has no CAN or the
interface is missing; with RPRIME_VCAN_REQUIRED=1 (the CI VM) that is a
failure instead.
"""
import os
import socket
import sys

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
