#!/usr/bin/python3
"""Interop of rprime-sim --can with real peers: can-utils and python3-can.

  interop.py cansend  --sim RPRIME_SIM --dbc DBC   a cansend motor frame moves the robot
  interop.py candump  --sim RPRIME_SIM --dbc DBC   a candump -L log decodes (DBC) into the simulator's ranges
  interop.py badinput --sim RPRIME_SIM --dbc DBC   bus-off error frames, wrong DLC, unknown ids: counted, not driven

Exit status: 0 pass, 1 fail, 77 skip (no CAN in this kernel / no vcan0;
with RPRIME_VCAN_REQUIRED=1 that is a failure instead).
"""
import argparse
import csv
import math
import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rprime_dbc  # noqa: E402
from vcan_env import IFACE, check, raw_socket, run_test, skip_or_fail  # noqa: E402


def require_vcan():
    raw_socket().close()
    for tool in ('cansend', 'candump'):
        if shutil.which(tool) is None:
            skip_or_fail(f'{tool} not found (tools/install-deps vcan installs can-utils)')


class Sim:
    """rprime-sim --can IFACE with a trace, stopped with SIGTERM."""

    def __init__(self, exe, workdir, seed=4):
        self.trace = os.path.join(workdir, 'trace.csv')
        self.log = open(os.path.join(workdir, 'sim.log'), 'w')
        self.proc = subprocess.Popen([exe, '--world', 'corridor', '--seed', str(seed), '--can', IFACE,
                                      '--can-trace', self.trace], stdout=self.log, stderr=subprocess.STDOUT)

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        rc = self.proc.wait(timeout=10)
        self.log.close()
        return rc

    def output(self):
        with open(self.log.name) as f:
            return f.read()

    def rows(self):
        out = []
        with open(self.trace) as f:
            for r in csv.DictReader(f):
                try:
                    out.append({k: float(v) for k, v in r.items()})
                except (TypeError, ValueError):
                    # A line read while half written: the VM's 9p mount
                    # (cache=loose) can show the file mid-update.
                    continue
        return out

    def last_row(self, timeout=5.0):
        """The newest trace row, waiting for the first one: the simulator
        publishes a cycle's frames before it writes the cycle's trace line."""
        end = time.monotonic() + timeout
        while True:
            rows = self.rows()
            if rows or time.monotonic() >= end:
                check(bool(rows), 'the simulator traced at least one cycle')
                return rows[-1]
            time.sleep(0.1)


class RawBus:
    """A plain AF_CAN raw socket (the python3-can peer is in test_candump;
    importing python-can costs ~15 s in the TCG VM, so the others skip it)."""
    FMT = '=IB3x8s'

    def __init__(self):
        self.s = raw_socket()

    def recv(self, timeout):
        self.s.settimeout(timeout)
        try:
            can_id, dlc, data = struct.unpack(self.FMT, self.s.recv(16))
        except socket.timeout:
            return None
        return can_id, bytes(data[:dlc])

    def drain(self):
        """Drops what is queued, so the next recv() is a fresh frame."""
        while self.recv(0.001) is not None:
            pass

    def close(self):
        self.s.close()


def wait_for(bus, name, db, timeout=10.0):
    """Receives until a frame of message `name` arrives; returns its signals."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        m = bus.recv(0.5)
        if m is None or m[0] & socket.CAN_ERR_FLAG or m[0] not in db.messages:
            continue
        n, values = db.decode(m[0], m[1])
        if n == name:
            return values
    raise AssertionError(f'no {name} frame within {timeout} s')


def motor_frame(db, v_mm_s, omega_deg_s, cycle=0):
    """cansend's id#data text for a velocity-mode motor_cmd, built from the DBC."""
    msg = db.by_name('motor_cmd')
    data = msg.encode({'mode': 0, 'action': 255, 'v': v_mm_s, 'omega': omega_deg_s, 'cycle': cycle})
    return f'{msg.frame_id:03X}#' + data.hex().upper()


def cansend(text):
    subprocess.run(['cansend', IFACE, text], check=True)


def test_cansend(args, work):
    db = rprime_dbc.Database(args.dbc)
    bus = RawBus()
    sim = Sim(args.sim, work)
    try:
        wait_for(bus, 'bump', db)
        time.sleep(0.3)
        before = sim.last_row()
        cansend(motor_frame(db, 200, 0))  # one frame: drive until the 500 ms watchdog
        bus.drain()
        status = wait_for(bus, 'robot_status', db)
        check(status['state'] == 1, f'robot_status says driving after the frame (state {status["state"]})')
        time.sleep(1.5)
        bus.drain()
        status = wait_for(bus, 'robot_status', db)
    finally:
        rc = sim.stop()
        bus.close()
    rows = sim.rows()
    after = rows[-1]
    moved = math.hypot(after['x_mm'] - before['x_mm'], after['y_mm'] - before['y_mm'])
    driving = sum(1 for r in rows if r['state'] == 1)
    print(f'one cansend frame at 200 mm/s moved the robot {moved:.0f} mm over {driving} cycles')
    check(rc == 0, 'rprime-sim exits 0 on SIGTERM')
    check(moved > 50, f'a cansend motor frame moves the simulated robot (moved {moved:.0f} mm)')
    check(status['state'] == 2 and status['watchdog_stops'] == 1,
          f'the watchdog stops it 500 ms later (state {status["state"]}, stops {status["watchdog_stops"]})')
    check(4 <= driving <= 7, f'it drove for ~5 cycles of 100 ms ({driving})')


def test_candump(args, work):
    try:
        import can
    except ImportError:
        skip_or_fail('python3-can is not installed (tools/install-deps vcan)')
    db = rprime_dbc.Database(args.dbc)
    log_path = os.path.join(work, 'candump.log')
    with open(log_path, 'w') as logf:
        dump = subprocess.Popen(['candump', '-L', IFACE], stdout=logf)
        time.sleep(0.3)
        sim = Sim(args.sim, work)
        try:
            time.sleep(0.5)
            # python3-can as the controller: 20 motor frames, 100 ms apart.
            frame = motor_frame(db, 150, 20)
            msg = can.Message(arbitration_id=int(frame[:3], 16), data=bytes.fromhex(frame[4:]),
                              is_extended_id=False)
            with can.interface.Bus(channel=IFACE, interface='socketcan') as bus:
                for _ in range(20):
                    bus.send(msg)
                    time.sleep(0.1)
            time.sleep(0.5)
        finally:
            rc = sim.stop()
            time.sleep(0.2)
            dump.send_signal(signal.SIGINT)
            dump.wait(timeout=5)
    check(rc == 0, 'rprime-sim exits 0 on SIGTERM')

    # python3-can reads the log; our DBC reader decodes it. A cycle's three
    # sonar frames go out back to back, so consecutive frames group a set.
    sets = []  # (cycle, {disc: range_mm}) in bus order
    motor = []
    for m in can.CanutilsLogReader(log_path):
        if m.is_error_frame or m.arbitration_id not in db.messages:
            continue
        name, v = db.decode(m.arbitration_id, m.data)
        if name.startswith('sonar_'):
            c = int(v['cycle'])
            if not sets or sets[-1][0] != c:
                sets.append((c, {}))
            for k, val in v.items():
                if k.startswith('range'):
                    sets[-1][1][int(k[5:])] = int(val)
        elif name == 'motor_cmd':
            motor.append(v)
    rows = sim.rows()
    check(len(rows) >= 20, f'the simulator traced {len(rows)} cycles')
    # Match the log's cycles to the trace's, in order (the counter is 8-bit).
    traced = [(int(r['cycle']), [int(r[f'range{i}']) for i in range(7)]) for r in rows]
    matched = 0
    t = 0
    for c, ranges in sets:
        if len(ranges) != 7:
            continue
        while t < len(traced) and traced[t][0] != c:
            t += 1
        if t == len(traced):
            break
        want = traced[t][1]
        got = [ranges[i] for i in range(7)]
        if got != want:
            raise AssertionError(f'cycle {c}: candump decodes {got}, the simulator reported {want}')
        matched += 1
        t += 1
    print(f'{matched} complete sonar cycles in the candump log, all equal to the simulator trace')
    check(matched >= 20, 'a candump -L log decodes per the DBC into the ranges the simulator reported')
    check(len(motor) >= 10 and all(abs(v['v'] - 150) < 1e-9 and abs(v['omega'] - 20) < 1e-9 for v in motor),
          f'the {len(motor)} motor_cmd frames in the log decode to v 150 mm/s, omega 20 deg/s')


def test_badinput(args, work):
    db = rprime_dbc.Database(args.dbc)
    bus = RawBus()
    sim = Sim(args.sim, work)
    try:
        wait_for(bus, 'bump', db)
        before = sim.last_row()
        # CAN_ERR_FLAG | CAN_ERR_BUSOFF, and bus-error | controller-problem error frames.
        for _ in range(5):
            cansend('20000040#0000000000000000')
            cansend('20000084#0004000000000000')
        cansend('100#00FF2C')                   # motor_cmd (300 mm/s) cut to DLC 3
        cansend('100#05FF2C01000000')           # mode 5
        cansend('100#01070000000000')           # action 7 in action mode
        cansend('123#1122')                     # unknown id
        cansend('00000100#00FF2C01000000')      # the motor id as an extended frame
        cansend('100#R')                        # remote frame
        time.sleep(0.6)
        bus.drain()
        status = wait_for(bus, 'robot_status', db)
        after = sim.last_row()
        alive = sim.proc.poll() is None
    finally:
        rc = sim.stop()
        bus.close()
    moved = math.hypot(after['x_mm'] - before['x_mm'], after['y_mm'] - before['y_mm'])
    check(alive and rc == 0, 'rprime-sim survives the bad input and exits 0')
    check(moved == 0.0 and after['state'] == 0, f'none of it drives the robot (moved {moved} mm, state {after["state"]})')
    check(status['bus_errors'] >= 10, f'robot_status counts the error frames (bus_errors {status["bus_errors"]})')
    check(status['rx_errors'] >= 3, f'robot_status counts the malformed frames (rx_errors {status["rx_errors"]})')
    out = sim.output()
    check('(5 bus-off)' in out, 'the simulator reports the 5 bus-off frames: ' + out.strip().splitlines()[-1])


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('test', choices=['cansend', 'candump', 'badinput'])
    p.add_argument('--sim', required=True, help='the rprime-sim executable')
    p.add_argument('--dbc', required=True, help='hal/can/rprime.dbc')
    args = p.parse_args()
    require_vcan()
    test = {'cansend': test_cansend, 'candump': test_candump, 'badinput': test_badinput}[args.test]
    return run_test(test, args, 'rprime-interop-', 'rprime-sim', 'sim.log')


if __name__ == '__main__':
    sys.exit(main())
