#!/usr/bin/python3
"""Builds the checked-in seed corpora fuzz/corpus/<target>/.

Sources, all real: PSOS captures of `rprime train --tcp` against
`rprime-sim` (fuzz/tools/capture_psos.py, JSON lines), the byte examples of
the PSOS facts doc (psos-protocol.md §1, §4), the CAN exchange written by
the fuzz build's can_seeds, the shipped worlds, maps and robots (and the
loader tests' data files), policy images saved by `rprime train`, and run
files of `rprime experiment --emit-jobs` jobs.

  fuzz/tools/make_corpus.py --capture lockstep.jsonl:1 --capture realtime.jsonl:0 \\
      --can-seeds build/fuzz/fuzz/can_seeds --policy table.rpt [--policy ...]

The number after a capture is the rprime-sim mode it was taken in (1 =
lock-step), written as the psos_server seed's mode byte. Existing seeds of
the same name are overwritten; nothing else in fuzz/corpus is touched.
"""
import argparse
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
CORPUS = ROOT / "fuzz" / "corpus"

# psos-protocol.md §1 and §4 examples (checksums computed there).
DOC_EXAMPLES = {
    "sync0-pulse": "FA FB 03 00 00 00",
    "sync1-open": "FA FB 03 01 00 01",
    "sync2-close": "FA FB 03 02 00 02",
    "open-int-1": "FA FB 06 01 3B 01 00 02 3B",
    "vel-300": "FA FB 06 0B 3B 2C 01 37 3C",
    "vel-minus-300": "FA FB 06 0B 1B 2C 01 37 1C",
    "polling-empty": "FA FB 05 03 2B 00 03 2B",
    "sip-example": "FA FB 21 32 E8 03 C8 00 00 01 28 00 D8 FF 78 00 00 00 01 00 00 00 02 03 88 13 04 D0 07"
                   " 00 00 00 FF 00 1F BD",
}


def write(target, name, data):
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(bytes(data))


def advance_records(gap_ms):
    out = bytearray()
    while gap_ms >= 5:
        step = min(gap_ms, 560)
        out.append(0x7F + step // 5)
        gap_ms -= (step // 5) * 5
    return out


def bytes_records(data):
    out = bytearray()
    for i in range(0, len(data), 128):
        part = data[i:i + 128]
        out.append(len(part) - 1)
        out += part
    return out


def script_of(records, direction, limit, extra_after=None):
    """The script of one side's chunks: bytes records with the time gaps between them."""
    out = bytearray()
    last_t = 0.0
    for r in records:
        if r["dir"] != direction:
            continue
        chunk = bytes.fromhex(r["hex"])
        rec = advance_records(int(round((r["t"] - last_t) * 1000))) + bytes_records(chunk)
        if extra_after is not None:
            rec += extra_after(chunk)
        if len(out) + len(rec) > limit:
            break
        out += rec
        last_t = r["t"]
    return out


def sip_velocity(chunk):
    # After robot bytes that hold a SIP (type 0x32/0x33), the controller answers: set_velocity(250, 0).
    if any(chunk[i] == 0xFA and chunk[i + 1] == 0xFB and chunk[i + 3] in (0x32, 0x33) for i in range(len(chunk) - 3)):
        return bytes([0xF0, 0xFA, 0x00, 0x00, 0x00])
    return b""


def from_capture(path, mode):
    records = [json.loads(line) for line in pathlib.Path(path).read_text().splitlines() if line.strip()]
    tag = "lockstep" if mode & 1 else "realtime"
    s2c = b"".join(bytes.fromhex(r["hex"]) for r in records if r["dir"] == "s2c")
    c2s = b"".join(bytes.fromhex(r["hex"]) for r in records if r["dir"] == "c2s")
    write("psos_parser", f"capture-{tag}-robot-bytes", s2c[:2048])
    write("psos_parser", f"capture-{tag}-client-bytes", c2s[:2048])
    # The client replays the robot's side from the robot's last SYNC0 echo before its SYNC2 reply
    # (an earlier, abandoned handshake would desynchronise the replay).
    s2c_idx = [i for i, r in enumerate(records) if r["dir"] == "s2c"]
    first_sync2 = next((i for i in s2c_idx if records[i]["hex"][6:8] == "02"), None)
    start = 0
    if first_sync2 is not None:
        echoes = [i for i in s2c_idx if i < first_sync2 and records[i]["hex"] == "fafb03000000"]
        start = echoes[-1] if echoes else 0
    t0 = records[start]["t"]
    replay = [dict(r, t=r["t"] - t0) for r in records[start:]]
    write("psos_client", f"capture-{tag}", script_of(replay, "s2c", 4000, sip_velocity))
    write("psos_server", f"capture-{tag}", bytes([mode]) + script_of(records, "c2s", 4000))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--capture", action="append", default=[], help="FILE.jsonl:MODE")
    ap.add_argument("--can-seeds", help="the fuzz build's can_seeds program")
    ap.add_argument("--policy", action="append", default=[], help="a policy image saved by rprime train")
    ap.add_argument("--run-json", action="append", default=[],
                    help="a run file written by an `rprime experiment --emit-jobs` job (results/runs/C-A-SEED.json)")
    args = ap.parse_args()

    for name, hexs in DOC_EXAMPLES.items():
        write("psos_parser", f"doc-{name}", bytes.fromhex(hexs))
    write("psos_parser", "doc-all-examples", b"".join(bytes.fromhex(h) for h in DOC_EXAMPLES.values()))
    # The doc's handshake as the robot answers it, then its SIP, for the client.
    # SYNC2 reply as rprime-sim sends it: name "rprime-sim", class "Pioneer", subclass "psos1m".
    sync_reply = bytes.fromhex("FA FB 03 00 00 00 FA FB 03 01 00 01"
                               " fafb1d02727072696d652d73696d0050696f6e6565720070736f73316d00ca76")
    write("psos_client", "doc-handshake-junk-sip",
          bytes_records(b"WMS2\r" + sync_reply) + bytes([0x90]) + bytes_records(bytes.fromhex(DOC_EXAMPLES["sip-example"])))
    write("psos_server", "doc-client-commands",
          bytes([0]) + b"".join(bytes_records(bytes.fromhex(DOC_EXAMPLES[k])) + bytes([0x93]) for k in
                                ("sync0-pulse", "sync1-open", "sync2-close", "open-int-1", "vel-300",
                                 "vel-minus-300", "polling-empty")))

    for spec in args.capture:
        path, _, mode = spec.rpartition(":")
        from_capture(path, int(mode))

    if args.can_seeds:
        with tempfile.TemporaryDirectory() as tmp:
            subprocess.run([args.can_seeds, tmp], check=True)
            for target in ("can_link", "can_frames", "can_robot"):
                for f in sorted(pathlib.Path(tmp, target).iterdir()):
                    write(target, f"exchange-{f.name}", f.read_bytes())

    for f in sorted((ROOT / "sim" / "worlds").glob("*.toml")) + sorted((ROOT / "tests" / "sim" / "data").glob("*.toml")):
        write("world_toml", f"{f.parent.name}-{f.name}", f.read_bytes())
    for f in sorted((ROOT / "sim" / "worlds").glob("*.map")) + sorted((ROOT / "tests" / "sim" / "data").glob("*.map")):
        write("aria_map", f"{f.parent.name}-{f.name}", f.read_bytes())
    for f in sorted((ROOT / "sim" / "robots").glob("*.toml")):
        write("robot_toml", f"shipped-{f.name}", f.read_bytes())

    for i, p in enumerate(args.policy):
        img = pathlib.Path(p).read_bytes()
        for mode in (0, 1, 2):
            write("policy_image", f"train-{i}-mode{mode}", bytes([mode]) + img)
        write("policy_image", f"train-{i}-truncated", bytes([0]) + img[:100])

    for p in args.run_json:
        write("run_json", "experiment-" + pathlib.Path(p).name, pathlib.Path(p).read_bytes())

    for d in sorted(CORPUS.iterdir()):
        files = list(d.iterdir())
        print(f"make_corpus: {d.name}: {len(files)} seeds, {sum(f.stat().st_size for f in files)} bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
