#!/usr/bin/python3
"""A CAN robot made from the DBC alone (raw AF_CAN sockets; every frame it
sends or reads is packed and unpacked by the DBC reader rprime_dbc.py),
driven by `rprime train --can`, sending what a robot should not: data that
must never reach the motors, and a link that goes away under Ctrl-C.

  peer_robot.py epoch  --rprime RPRIME --dbc DBC   a frame 30 cycles ahead after a link loss: the next fresh
                                                   sets drive, the frame never does; controller_status every 100 ms
  peer_robot.py replay --rprime RPRIME --dbc DBC   one old set re-sent after each loss: never driven again;
                                                   sonars valid at 0 or 65535 mm: bad values, never driven
  peer_robot.py sigint --rprime RPRIME --dbc DBC   Ctrl-C while the link is down: stop sent, exit 130 at once;
                                                   --give-up 1: exit 1 about 1 s after the loss

Exit status: 0 pass, 1 fail, 77 skip (no CAN in this kernel / no vcan0;
with RPRIME_VCAN_REQUIRED=1 that is a failure instead).
"""
import argparse
import os
import signal
import socket
import struct
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rprime_dbc  # noqa: E402
from vcan_env import IFACE, check, raw_socket, run_test  # noqa: E402

FMT = '=IB3x8s'
FAR = [3000] * 7
DB = None  # the rprime_dbc.Database of --dbc, read once in main()


def frame(name, **values):
    """(id, data) of DBC message `name` with the signals given (others 0)."""
    m = DB.by_name(name)
    return m.frame_id, m.encode(values)


def frame_id(name):
    return DB.by_name(name).frame_id


def sonar_frame(part, cycle, ranges, valid=0x7):
    """sonar_a/b/c (part 0/1/2) of one cycle: its discs' valid bits and ranges."""
    first = 3 * part
    values = {'cycle': cycle & 0xFF}
    for k, r in enumerate(ranges[:3 if part < 2 else 1]):
        values[f'valid{first + k}'] = (valid >> k) & 1
        values[f'range{first + k}'] = r
    return frame(('sonar_a', 'sonar_b', 'sonar_c')[part], **values)


class Robot:
    """Sends one sensor cycle every 100 ms while `sending`; records every
    frame the controller sends, with its arrival time."""

    def __init__(self):
        self.tx = raw_socket()
        self.rx = raw_socket()
        self.listen_ids = {frame_id(n): n for n in ('motor_cmd', 'stop', 'controller_status')}
        self.rx.settimeout(0.05)
        self.cycle = 0
        self.ranges = list(FAR)
        self.valid = 0x7F
        self.sending = False
        self.lock = threading.Lock()
        self.heard = []  # (monotonic s, id, data)
        self.sent_cycles = []  # (monotonic s when its first frame was sent, cycle, ranges)
        self.done = False
        self.threads = [threading.Thread(target=self._send, daemon=True),
                        threading.Thread(target=self._listen, daemon=True)]
        for t in self.threads:
            t.start()

    def send(self, can_id, data):
        self.tx.send(struct.pack(FMT, can_id, len(data), data.ljust(8, b'\0')))

    def send_cycle(self, cycle, ranges, valid=0x7F):
        """Sends one sensor set; sent_cycles records when its first frame went out
        (an answer to the set can only come after that, but may be heard before
        the last frame's send() returns)."""
        started = time.monotonic()
        for part in range(3):
            first = 3 * part
            bits = (valid >> first) & (0x7 if part < 2 else 0x1)
            self.send(*sonar_frame(part, cycle, ranges[first:first + 3], bits))
        self.send(*frame('bump', cycle=cycle & 0xFF))
        with self.lock:
            self.sent_cycles.append((started, cycle & 0xFF, list(ranges)))

    def _send(self):
        next_t = time.monotonic()
        while not self.done:
            if self.sending:
                with self.lock:
                    c, r, v = self.cycle, list(self.ranges), self.valid
                    self.cycle = (self.cycle + 1) & 0xFF
                self.send_cycle(c, r, v)
            next_t += 0.1
            time.sleep(max(0.0, next_t - time.monotonic()))

    def _listen(self):
        while not self.done:
            try:
                can_id, dlc, data = struct.unpack(FMT, self.rx.recv(16))
            except socket.timeout:
                continue
            except OSError:
                return
            name = self.listen_ids.get(can_id)
            if name is not None:
                values = DB.by_name(name).decode(bytes(data[:dlc]))
                with self.lock:
                    self.heard.append((time.monotonic(), name, values))

    def motor_since(self, t0, t1=None):
        """(time, cycle answered, moving) of the controller's motor_cmd frames in [t0, t1)."""
        out = []
        with self.lock:
            for t, name, m in self.heard:
                if name == 'motor_cmd' and t >= t0 and (t1 is None or t < t1):
                    out.append((t, m['cycle'], m['mode'] == 1 or m['v'] != 0 or m['omega'] != 0))  # mode 1: an action
        return out

    def close(self):
        self.done = True
        for t in self.threads:
            t.join(timeout=2)
        self.tx.close()
        self.rx.close()


class Controller:
    def __init__(self, exe, work, extra=()):
        self.log = open(os.path.join(work, 'rprime.log'), 'w')
        self.proc = subprocess.Popen([exe, 'train', '--can', IFACE, '--teacher-steps', '100000', '--steps', '1',
                                      '--no-plot', '--out', os.path.join(work, 'out'), *extra],
                                     stdout=self.log, stderr=subprocess.STDOUT)

    def interrupt(self, sig=signal.SIGINT, timeout=10):
        t0 = time.monotonic()
        self.proc.send_signal(sig)
        rc = self.proc.wait(timeout=timeout)
        return rc, time.monotonic() - t0

    def wait(self, timeout):
        return self.proc.wait(timeout=timeout)

    def output(self):
        self.log.flush()
        with open(self.log.name) as f:
            return f.read()

    def ctrl_c(self):
        """Interrupts the run; checks it exits 130. Returns: its output."""
        rc, _ = self.interrupt()
        check(rc == 130, f'Ctrl-C exits 130 (rc {rc})')
        return self.output()

    def kill(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        self.log.close()


def wait_driving(robot, since, timeout=8.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if any(m[2] for m in robot.motor_since(since)):
            return True
        time.sleep(0.05)
    return False


def last_can_line(out, word):
    """The last '[can ...' totals line of out that has `word`, printed."""
    last = [line for line in out.splitlines() if line.startswith('[can ') and word in line][-1]
    print(last)
    return last


def test_epoch(args, work):
    robot = Robot()
    ctl = None
    try:
        robot.cycle = 100
        robot.sending = True
        ctl = Controller(args.rprime, work)
        check(wait_driving(robot, 0.0), 'the controller drives the robot')
        time.sleep(2.0)
        # The heartbeat over 2 s of a running controller.
        t_hb = time.monotonic()
        time.sleep(3.0)
        with robot.lock:
            hb = [t for t, name, _ in robot.heard if name == 'controller_status' and t >= t_hb]
        gaps = [b - a for a, b in zip(hb, hb[1:])]
        rate = (len(hb) - 1) / (hb[-1] - hb[0]) if len(hb) > 1 else 0.0
        print(f'controller_status: {len(hb)} frames in 3 s, {rate:.1f}/s, largest gap {max(gaps) * 1000:.0f} ms')
        check(rate >= 9.0, f'controller_status goes out at its 100 ms period ({rate:.1f}/s)')
        check(max(gaps) < 0.16, f'no controller_status gap near two periods ({max(gaps) * 1000:.0f} ms)')
        # A link loss, then one in-spec sonar_a 30 cycles ahead of ours.
        robot.sending = False
        time.sleep(0.6)
        with robot.lock:
            ghost = (robot.cycle + 30) & 0xFF
        robot.send(*sonar_frame(0, ghost, [1111, 2222, 3333]))
        time.sleep(0.05)
        t_resume = time.monotonic()
        robot.sending = True
        check(wait_driving(robot, t_resume, 3.0), 'the controller drives again after the loss')
        first = next(m for m in robot.motor_since(t_resume) if m[2])
        delay = first[0] - t_resume
        print(f'first motion command {delay * 1000:.0f} ms after the robot resumed')
        check(delay < 1.0, f'fresh sets drive within a second, not after 29 stale ones ({delay:.2f} s)')
        time.sleep(3.5)  # past the ghost's cycle number coming round for real
        out = ctl.ctrl_c()
        check('gave up' not in out, 'the controller did not give up on a robot sending valid sets')
        # No motion ever answered the ghost's cycle before the robot really sent that cycle.
        with robot.lock:
            real_ghost_t = min((t for t, c, _ in robot.sent_cycles if c == ghost and t > t_resume), default=None)
        early = [m for m in robot.motor_since(t_resume, real_ghost_t) if m[2] and m[1] == ghost]
        check(not early, f'no motion command answered the ghost frame\'s cycle {ghost} ({len(early)})')
        last = last_can_line(out, 'stale')
        check(' stale 0,' in last, 'no valid set was dropped as stale')
    finally:
        if ctl:
            ctl.kill()
        robot.close()


def test_replay(args, work):
    robot = Robot()
    ctl = None
    try:
        robot.cycle = 150
        robot.sending = True
        ctl = Controller(args.rprime, work)
        check(wait_driving(robot, 0.0), 'the controller drives the robot')
        time.sleep(0.5)
        # Stop at cycle 163, then re-send that one set after each of four losses.
        while robot.cycle != 164:
            time.sleep(0.01)
        robot.sending = False
        t_loss = time.monotonic()
        for _ in range(4):
            time.sleep(0.5)
            for _ in range(3):
                robot.send_cycle(163, FAR)
                time.sleep(0.1)
        moving = [m for m in robot.motor_since(t_loss + 0.45) if m[2]]
        check(not moving, f'a robot re-sending cycle 163 got no motion command after the loss ({len(moving)})')
        # Physically impossible readings: all seven valid at 0 mm, then at 65535 mm.
        robot.cycle = 10
        robot.sending = True
        check(wait_driving(robot, time.monotonic(), 3.0), 'fresh advancing cycles drive again')
        time.sleep(0.5)
        for bad in (0, 65535):
            with robot.lock:
                robot.ranges = [bad] * 7
                bad_from = robot.cycle
            t_bad = time.monotonic()
            time.sleep(1.0)
            with robot.lock:
                robot.ranges = list(FAR)
                bad_to = robot.cycle
            bad_cycles = {c & 0xFF for c in range(bad_from, bad_to)}
            answered = [m for m in robot.motor_since(t_bad) if m[2] and m[1] in bad_cycles]
            check(not answered, f'no motion command answered the {len(bad_cycles)} cycles with every sonar at {bad} mm')
            check(wait_driving(robot, time.monotonic(), 3.0), f'valid readings drive again after the {bad} mm ones')
        out = ctl.ctrl_c()
        last = last_can_line(out, 'bad value')
        bad_values = int(last.split('bad value ')[1].split(',')[0])
        check(bad_values >= 30, f'the impossible readings were counted as bad values ({bad_values})')
    finally:
        if ctl:
            ctl.kill()
        robot.close()


def test_sigint(args, work):
    robot = Robot()
    ctl = None
    try:
        robot.sending = True
        ctl = Controller(args.rprime, work)
        check(wait_driving(robot, 0.0), 'the controller drives the robot')
        time.sleep(0.5)
        robot.sending = False
        time.sleep(1.0)  # the link is down (300 ms) and the controller waits for the robot
        t_int = time.monotonic()
        rc, took = ctl.interrupt(timeout=15)
        out = ctl.output()
        with robot.lock:
            stops = [t for t, name, m in robot.heard if name == 'stop' and t >= t_int and m['reason'] == 2]
        print(f'Ctrl-C with the link down: exit {rc} after {took * 1000:.0f} ms')
        check(rc == 130, f'Ctrl-C while the link is down exits 130 (rc {rc})')
        check(took < 0.5, f'... at once ({took * 1000:.0f} ms)')
        check(bool(stops), 'the stop (reason shutdown) went out before the exit')
        check('robot stopped' in out, 'it says the robot is stopped')
        ctl.kill()
        ctl = None
        # --give-up 1: a robot that does not come back ends the run about 1 s after the loss.
        robot.sending = True
        ctl = Controller(args.rprime, work, ('--give-up', '1'))
        check(wait_driving(robot, time.monotonic()), 'the controller drives the robot')
        robot.sending = False
        t_stop = time.monotonic()
        rc = ctl.wait(timeout=15)
        took = time.monotonic() - t_stop
        out = ctl.output()
        print(f'--give-up 1: exit {rc} {took:.2f} s after the robot went quiet')
        check(rc == 1, f'giving up exits 1 (rc {rc})')
        check(1.0 <= took < 2.5, f'--give-up 1 gives up 1 s after the 300 ms link loss ({took:.2f} s)')
        check('gave up waiting for the robot after 1 s (--give-up)' in out, 'it says why, naming the flag')
    finally:
        if ctl:
            ctl.kill()
        robot.close()


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('test', choices=['epoch', 'replay', 'sigint'])
    p.add_argument('--rprime', required=True, help='the rprime executable')
    p.add_argument('--dbc', required=True, help='hal/can/rprime.dbc')
    args = p.parse_args()
    global DB
    DB = rprime_dbc.Database(args.dbc)
    raw_socket().close()
    test = {'epoch': test_epoch, 'replay': test_replay, 'sigint': test_sigint}[args.test]
    return run_test(test, args, 'rprime-peer-', 'rprime', 'rprime.log', log_tail=4000)


if __name__ == '__main__':
    sys.exit(main())
