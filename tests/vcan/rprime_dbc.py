"""A small DBC reader: enough of the format to decode hal/can/rprime.dbc.

cantools is not in Debian 12 and python3-can cannot parse DBC files, so the
interop tests carry this. It reads BO_ (messages), SG_ (signals: Intel byte
order, signed or not, factor/offset, range, unit) and VAL_ (value names); it
ignores everything else. No multiplexing; a Motorola (@0) signal is refused,
rprime has none.
"""
import re

_BO = re.compile(r'^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)')
_SG = re.compile(r'^\s+SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*'
                 r'\(([^,]+),([^)]+)\)\s*\[([^|]+)\|([^\]]+)\]\s*"([^"]*)"\s*(.*)$')
_VAL = re.compile(r'^VAL_\s+(\d+)\s+(\w+)\s+(.*);')


class Signal:
    def __init__(self, name, start, length, little_endian, signed, factor, offset, minimum, maximum, unit):
        self.name, self.start, self.length = name, start, length
        self.little_endian, self.signed = little_endian, signed
        self.factor, self.offset = factor, offset
        self.minimum, self.maximum, self.unit = minimum, maximum, unit
        self.values = {}

    def raw(self, data):
        if not self.little_endian:
            raise ValueError(f'{self.name}: Motorola byte order is not supported')
        v = int.from_bytes(bytes(data).ljust(8, b'\0'), 'little')
        r = (v >> self.start) & ((1 << self.length) - 1)
        if self.signed and r >> (self.length - 1):
            r -= 1 << self.length
        return r

    def decode(self, data):
        return self.raw(data) * self.factor + self.offset


class Message:
    def __init__(self, frame_id, name, dlc, sender):
        self.frame_id, self.name, self.dlc, self.sender = frame_id, name, dlc, sender
        self.signals = {}

    def decode(self, data):
        """Physical value of every signal. Raises ValueError on a wrong length."""
        if len(data) != self.dlc:
            raise ValueError(f'{self.name}: {len(data)} bytes, the DBC says {self.dlc}')
        return {n: s.decode(data) for n, s in self.signals.items()}

    def encode(self, values):
        """The frame's dlc bytes for {signal: physical value}; signals not given are 0.
        Values are scaled and offset per the DBC and cut to the signal's bits."""
        raw = 0
        for name, phys in values.items():
            sig = self.signals[name]
            if not sig.little_endian:
                raise ValueError(f'{sig.name}: Motorola byte order is not supported')
            r = round((phys - sig.offset) / sig.factor)
            raw |= (r & ((1 << sig.length) - 1)) << sig.start
        return raw.to_bytes(8, 'little')[:self.dlc]


class Database:
    def __init__(self, path):
        self.messages = {}
        current = None
        with open(path, encoding='utf-8') as f:
            for line in f:
                line = line.rstrip('\n')
                m = _BO.match(line)
                if m:
                    current = Message(int(m.group(1)), m.group(2), int(m.group(3)), m.group(4))
                    self.messages[current.frame_id] = current
                    continue
                m = _SG.match(line)
                if m and current is not None:
                    s = Signal(m.group(1), int(m.group(2)), int(m.group(3)), m.group(4) == '1', m.group(5) == '-',
                               float(m.group(6)), float(m.group(7)), float(m.group(8)), float(m.group(9)),
                               m.group(10))
                    current.signals[s.name] = s
                    continue
                if not line.startswith(' '):
                    current = None
                m = _VAL.match(line)
                if m:
                    msg = self.messages.get(int(m.group(1)))
                    if msg and m.group(2) in msg.signals:
                        pairs = re.findall(r'(-?\d+)\s+"([^"]*)"', m.group(3))
                        msg.signals[m.group(2)].values = {int(k): v for k, v in pairs}

    def by_name(self, name):
        for m in self.messages.values():
            if m.name == name:
                return m
        raise KeyError(name)

    def decode(self, frame_id, data):
        """(message name, {signal: value}). Raises KeyError for an unknown id."""
        m = self.messages[frame_id]
        return m.name, m.decode(data)
