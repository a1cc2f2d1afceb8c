"""Live streams soak: glove 120 Hz, Leap 110 Hz and Myo 200 Hz together for N seconds.

The three replay servers run in a child process (as the devices' own services do: Axis
Neuron, the Leap service, a Myo bridge), looping synthetic recordings with increasing
device timestamps; this process runs the three live clients and one consumer thread that drains
their ring buffers every 10 ms, as a scenario's loop would. Reported, per stream and overall:

* `frames_lost`: messages the servers sent that were never parsed (sent − received), and
  `malformed`, `overwritten` (ring), `reconnects`;
* `latency_ms` p50 / p99 / max: from `time.perf_counter()` just before the server's send
  to the client's parsed sample (`Sample.received`). `perf_counter` is CLOCK_MONOTONIC,
  shared by both processes. Frames are matched by identity (Leap id, Myo timestamp,
  glove order with every row checked against the recording);
* `memory`: this process's resident set after warm-up, at the end, and the growth
  extrapolated to 10 minutes from a least-squares slope over one RSS sample a second
  (`growth_mb_per_10min`); the clients must stay flat however long they run;
* `baseline_raw_tcp_ms`: a fourth stream running alongside, bare numbered lines at
  200 Hz over plain loopback TCP read by a plain socket loop (no client, no parsing):
  what the machine itself costs at the same moment (this is a shared 2-core machine, so
  its scheduling stalls show up in both).

Targets (issue 7): no frame lost on loopback, p99 under 5 ms, memory flat (< 5 MB / 10 min).
Run: `.venv/bin/python benchmarks/live.py [--seconds N]` (default 60, at most 600).
"""

from __future__ import annotations

import argparse
import json
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

RATES = {"glove": 120.0, "leap": 110.0, "myo": 200.0}
RAW_RATE = 200.0
LEAP_T0, MYO_T0, MYO_GAP = 1_000_000, 2_000_000, 5_000


def _recordings(seed: int = 0):
    """Short synthetic recordings the servers loop (the same ones in both processes)."""
    from sensors.bvh import BvhMotion
    from sensors.leap import LeapFinger, LeapFrame, LeapHand
    from sensors.myo import MyoRecording
    from sensors.neuron import neuron_skeleton

    rng = np.random.default_rng(seed)
    glove = BvhMotion(neuron_skeleton(), 1 / RATES["glove"],
                      np.round(rng.normal(scale=30, size=(600, 180)), 6))
    leap = []
    for i in range(550):
        fingers = {f: LeapFinger(f, rng.normal(size=(5, 3)) * 20) for f in range(5)}
        hand = LeapHand(1, "right", rng.normal(size=3) * 40 + [0, 200, 0],
                        np.array([0.0, -1, 0]), np.array([0.0, 0, -1]), fingers)
        leap.append(LeapFrame(i, LEAP_T0 + 9_091 * i, (hand,)))
    myo = MyoRecording(MYO_T0 + MYO_GAP * np.arange(2000, dtype=np.int64),
                       rng.integers(-128, 128, (2000, 8)).astype(np.int8))
    return glove, leap, myo


def serve_child(seconds: float, out: Path) -> None:
    """The devices: three looping replay servers; send times saved to `out` at the end."""
    from sensors.replay.devices import glove_server, leap_server, myo_server
    from sensors.replay.server import ReplayServer, TcpBroadcast

    glove, leap, myo = _recordings()
    cap = {k: int(seconds * r * 1.2) + 1000 for k, r in {**RATES, "raw": RAW_RATE}.items()}
    sent = {k: np.full(n, np.nan) for k, n in cap.items()}

    def record(kind: str):
        arr = sent[kind]
        return lambda i, t: arr.__setitem__(i, t) if i < len(arr) else None

    servers = {"glove": glove_server(glove, rate=RATES["glove"], loop=True,
                                     on_send=record("glove")),
               "leap": leap_server(leap, rate=RATES["leap"], loop=True, on_send=record("leap")),
               "myo": myo_server(myo, rate=RATES["myo"], loop=True, on_send=record("myo")),
               "raw": ReplayServer(TcpBroadcast(), lambda i: f"{i}\n", 1, RAW_RATE, loop=True,
                                   on_send=record("raw"))}
    for s in servers.values():
        s.start()
    print(json.dumps({k: s.port for k, s in servers.items()}), flush=True)
    while not all(s.transport.has_clients() for s in servers.values()):
        time.sleep(0.005)
    time.sleep(seconds)
    for s in servers.values():
        s.stop()
    np.savez(out, **sent)
    print(json.dumps({k: s.sent for k, s in servers.items()}), flush=True)


def _rss_mb() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def _read_raw(port: int, received: np.ndarray) -> None:
    """The baseline's reader: a plain socket loop stamping each numbered line."""
    with socket.create_connection(("127.0.0.1", port)) as sock:
        buffer = b""
        while data := sock.recv(4096):
            now = time.perf_counter()
            *lines, buffer = (buffer + data).split(b"\n")
            for line in lines:
                if int(line) < len(received):
                    received[int(line)] = now


def _percentiles(latency_s: np.ndarray) -> dict:
    ms = 1000 * latency_s
    if not len(ms):
        return {"p50": None, "p99": None, "max": None}
    return {"p50": round(float(np.percentile(ms, 50)), 3),
            "p99": round(float(np.percentile(ms, 99)), 3), "max": round(float(ms.max()), 3)}


def _ratio(latency: np.ndarray, baseline: np.ndarray) -> float | None:
    if not len(latency) or not len(baseline):
        return None
    return round(float(np.percentile(latency, 99) / np.percentile(baseline, 99)), 2)


def soak(seconds: float) -> dict:
    from sensors.live.address import parse_address
    from sensors.live.glove import GloveClient
    from sensors.live.leap import LeapClient
    from sensors.live.myo import MyoClient

    glove_rec, _, _ = _recordings()
    cap = {k: int(seconds * r * 1.2) + 1000 for k, r in {**RATES, "raw": RAW_RATE}.items()}
    received = {k: np.full(n, np.nan) for k, n in cap.items()}
    counts = dict.fromkeys(RATES, 0)
    glove_mismatch = [0]
    with tempfile.TemporaryDirectory() as tmp:
        sent_file = Path(tmp) / "sent.npz"
        child = subprocess.Popen([sys.executable, __file__, "--serve-child", str(seconds),
                                  str(sent_file)], stdout=subprocess.PIPE, text=True)
        ports = json.loads(child.stdout.readline())
        clients = {
            "glove": GloveClient(parse_address(f"live:glove://127.0.0.1:{ports['glove']}")),
            "leap": LeapClient(parse_address(f"live:leap://127.0.0.1:{ports['leap']}")),
            "myo": MyoClient(parse_address(f"live:myo://127.0.0.1:{ports['myo']}")),
        }
        index = {"glove": lambda s, k: k,
                 "leap": lambda s, k: s.value.id,
                 "myo": lambda s, k: (s.value.timestamp - MYO_T0) // MYO_GAP}
        stop = threading.Event()

        def consume() -> None:
            """One consumer for the three streams, as a scenario's loop would be."""
            while True:
                done = stop.is_set()
                for kind, client in clients.items():
                    arr = received[kind]
                    for sample in client.ring.drain():
                        i = int(index[kind](sample, counts[kind]))
                        if kind == "glove" and not np.array_equal(
                                sample.value, glove_rec.values[i % glove_rec.n_frames]):
                            glove_mismatch[0] += 1
                        if 0 <= i < len(arr):
                            arr[i] = sample.received
                        counts[kind] += 1
                if done:
                    return
                time.sleep(0.01)

        raw = threading.Thread(target=_read_raw, args=(ports["raw"], received["raw"]),
                               daemon=True)
        raw.start()
        for c in clients.values():
            c.start()
        consumer = threading.Thread(target=consume, daemon=True)
        consumer.start()
        rss: list[tuple[float, float]] = []
        started = time.perf_counter()
        while child.poll() is None:
            rss.append((time.perf_counter() - started, _rss_mb()))
            time.sleep(1.0)
        totals = json.loads(child.stdout.readline() or "{}")
        time.sleep(0.5)  # the last messages in flight
        stop.set()
        consumer.join(timeout=5)
        statuses = {k: c.status() for k, c in clients.items()}
        for c in clients.values():
            c.close()
        sent = dict(np.load(sent_file))
    warm = [(t, m) for t, m in rss if t >= min(10.0, seconds / 4)] or rss
    times, mbs = np.array(warm).T
    slope = float(np.polyfit(times, mbs, 1)[0]) if len(warm) >= 3 else 0.0
    streams, all_latency = {}, []
    for kind in RATES:
        ok = ~np.isnan(sent[kind]) & ~np.isnan(received[kind])
        latency = received[kind][ok] - sent[kind][ok]
        all_latency.append(latency)
        st = statuses[kind]
        streams[kind] = {
            "rate_hz": RATES[kind], "sent": int(totals.get(kind, 0)),
            "received": counts[kind],
            "frames_lost": int(totals.get(kind, 0)) - counts[kind],
            "malformed": st.malformed, "overwritten": st.overwritten,
            "reconnects": st.reconnects, "latency_ms": _percentiles(latency)}
    streams["glove"]["rows_differing_from_recording"] = glove_mismatch[0]
    ok = ~np.isnan(sent["raw"]) & ~np.isnan(received["raw"])
    baseline = received["raw"][ok] - sent["raw"][ok]
    return {
        "seconds": seconds,
        "frames_lost": sum(s["frames_lost"] for s in streams.values()),
        "latency_ms": _percentiles(np.concatenate(all_latency)),
        "streams": streams,
        "memory": {"rss_after_warmup_mb": round(warm[0][1], 1),
                   "rss_end_mb": round(rss[-1][1], 1),
                   "growth_mb": round(rss[-1][1] - warm[0][1], 2),
                   "growth_mb_per_10min": round(slope * 600, 2)},
        "baseline_raw_tcp_ms": _percentiles(baseline),
        "p99_over_baseline_p99": _ratio(np.concatenate(all_latency), baseline),
        "targets": {"frames_lost": 0, "p99_ms": 5.0, "growth_mb_per_10min": 5.0},
    }


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] == "--serve-child":
        serve_child(float(sys.argv[2]), Path(sys.argv[3]))
        return
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="soak length (≤ 600)")
    args = parser.parse_args()
    if not 0 < args.seconds <= 600:
        parser.error("--seconds must be in (0, 600]")
    print(json.dumps(soak(args.seconds)))


if __name__ == "__main__":
    main()
