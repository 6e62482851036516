#!/usr/bin/python3
"""Records a real PSOS session for the fuzz seed corpora.

Starts `rprime-sim --tcp` (lock-step or real time), puts a logging TCP
proxy between it and `rprime train --tcp`, and writes every chunk each side
sent, with its time, as JSON lines {"t": seconds, "dir": "c2s"|"s2c",
"hex": "..."} to OUT. fuzz/tools/make_corpus.py turns that into seeds.

  fuzz/tools/capture_psos.py --rprime build/dev/targets/host/rprime \\
      --sim build/dev/sim/app/rprime-sim --out capture.jsonl [--realtime]
"""
import argparse
import json
import os
import selectors
import socket
import subprocess
import sys
import tempfile
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rprime", required=True)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--realtime", action="store_true", help="rprime-sim without --lockstep")
    ap.add_argument("--teacher-steps", default="15")
    ap.add_argument("--steps", default="25")
    args = ap.parse_args()

    sim_port, proxy_port = free_port(), free_port()
    sim_cmd = [args.sim, "--world", "corridor", "--tcp", f"127.0.0.1:{sim_port}", "--duration", "60"]
    if not args.realtime:
        sim_cmd.append("--lockstep")
    sim = subprocess.Popen(sim_cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    sim.stdout.readline()  # "listening on ..."
    listener = socket.socket()
    listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    listener.bind(("127.0.0.1", proxy_port))
    listener.listen(1)
    with tempfile.TemporaryDirectory() as out_dir:
        ctl = subprocess.Popen([args.rprime, "train", "--tcp", f"127.0.0.1:{proxy_port}",
                                "--teacher-steps", args.teacher_steps, "--steps", args.steps,
                                "--no-plot", "--out", out_dir],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        client, _ = listener.accept()
        upstream = socket.create_connection(("127.0.0.1", sim_port))
        sel = selectors.DefaultSelector()
        sel.register(client, selectors.EVENT_READ, ("c2s", upstream))
        sel.register(upstream, selectors.EVENT_READ, ("s2c", client))
        start = time.monotonic()
        records = []
        open_ends = 2
        while open_ends > 0:
            events = sel.select(timeout=5)
            if not events:
                break
            for key, _ in events:
                direction, peer = key.data
                data = key.fileobj.recv(4096)
                if not data:
                    sel.unregister(key.fileobj)
                    open_ends -= 1
                    try:
                        peer.shutdown(socket.SHUT_WR)
                    except OSError:
                        pass
                    continue
                records.append({"t": round(time.monotonic() - start, 6), "dir": direction, "hex": data.hex()})
                peer.sendall(data)
        ctl.wait(timeout=30)
    sim.terminate()
    sim.wait(timeout=10)
    with open(args.out, "w") as f:
        for r in records:
            f.write(json.dumps(r) + "\n")
    sent = {d: sum(len(r["hex"]) // 2 for r in records if r["dir"] == d) for d in ("c2s", "s2c")}
    print(f"capture_psos: {len(records)} chunks, client->robot {sent['c2s']} B, robot->client {sent['s2c']} B -> {args.out}")
    return 0 if ctl.returncode == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
