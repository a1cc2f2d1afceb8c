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
  what the machine itself costs at the same moment (on a shared machine its scheduling
  stalls show up in both);
* `conditions`: the load average at the start and end, the cores this process may use
  and the CPU seconds of both processes (`benchmarks/_common.py`).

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

# benchmarks/engines.py is named like the `engines` package: keep this folder off the
# path (the repository root goes first instead, for `benchmarks._common`)
sys.path = [str(Path(__file__).resolve().parent.parent)] + [
    p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]

import numpy as np  # noqa: E402

from benchmarks._common import Conditions  # noqa: E402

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


class Consumer:
    """One thread draining the three clients' rings every 10 ms, as a scenario's loop would:
    stamps each sample's arrival by its frame number and checks glove rows against the
    recording."""

    def __init__(self, clients: dict, received: dict[str, np.ndarray], glove) -> None:
        self.clients, self.received, self.glove = clients, received, glove
        self.counts = dict.fromkeys(clients, 0)
        self.glove_mismatch = 0
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)

    def _index(self, kind: str, sample) -> int:
        """The frame number the servers stamped: glove in order, Leap id, Myo timestamp."""
        if kind == "glove":
            return self.counts[kind]
        if kind == "leap":
            return sample.value.id
        return int((sample.value.timestamp - MYO_T0) // MYO_GAP)

    def drain(self) -> None:
        for kind, client in self.clients.items():
            arr = self.received[kind]
            for sample in client.ring.drain():
                i = self._index(kind, sample)
                if kind == "glove" and not np.array_equal(
                        sample.value, self.glove.values[i % self.glove.n_frames]):
                    self.glove_mismatch += 1
                if 0 <= i < len(arr):
                    arr[i] = sample.received
                self.counts[kind] += 1

    def _run(self) -> None:
        while True:
            done = self.stop.is_set()  # read before draining: the last drain follows it
            self.drain()
            if done:
                return
            time.sleep(0.01)


def _clients(ports: dict[str, int]) -> dict:
    from sensors.live.address import parse_address
    from sensors.live.glove import GloveClient
    from sensors.live.leap import LeapClient
    from sensors.live.myo import MyoClient

    kinds = {"glove": GloveClient, "leap": LeapClient, "myo": MyoClient}
    return {kind: cls(parse_address(f"live:{kind}://127.0.0.1:{ports[kind]}"))
            for kind, cls in kinds.items()}


def _latency(sent: np.ndarray, received: np.ndarray) -> np.ndarray:
    ok = ~np.isnan(sent) & ~np.isnan(received)
    return received[ok] - sent[ok]


def _memory(rss: list[tuple[float, float]], seconds: float) -> dict:
    """Resident set after warm-up and at the end; growth extrapolated to 10 minutes."""
    warm = [(t, m) for t, m in rss if t >= min(10.0, seconds / 4)] or rss
    times, mbs = np.array(warm).T
    slope = float(np.polyfit(times, mbs, 1)[0]) if len(warm) >= 3 else 0.0
    return {"rss_after_warmup_mb": round(warm[0][1], 1), "rss_end_mb": round(rss[-1][1], 1),
            "growth_mb": round(rss[-1][1] - warm[0][1], 2),
            "growth_mb_per_10min": round(slope * 600, 2)}


def _report(seconds: float, sent: dict, received: dict, totals: dict, consumer: Consumer,
            statuses: dict, rss: list[tuple[float, float]]) -> dict:
    streams, all_latency = {}, []
    for kind in RATES:
        latency = _latency(sent[kind], received[kind])
        all_latency.append(latency)
        st, count = statuses[kind], consumer.counts[kind]
        streams[kind] = {
            "rate_hz": RATES[kind], "sent": int(totals.get(kind, 0)), "received": count,
            "frames_lost": int(totals.get(kind, 0)) - count,
            "malformed": st.malformed, "overwritten": st.overwritten,
            "reconnects": st.reconnects, "latency_ms": _percentiles(latency)}
    streams["glove"]["rows_differing_from_recording"] = consumer.glove_mismatch
    baseline = _latency(sent["raw"], received["raw"])
    return {
        "seconds": seconds,
        "frames_lost": sum(s["frames_lost"] for s in streams.values()),
        "latency_ms": _percentiles(np.concatenate(all_latency)),
        "streams": streams,
        "memory": _memory(rss, seconds),
        "baseline_raw_tcp_ms": _percentiles(baseline),
        "p99_over_baseline_p99": _ratio(np.concatenate(all_latency), baseline),
        "targets": {"frames_lost": 0, "p99_ms": 5.0, "growth_mb_per_10min": 5.0},
    }


def soak(seconds: float) -> dict:
    """Servers in a child process for `seconds`, clients and the consumer here; the report."""
    cap = {k: int(seconds * r * 1.2) + 1000 for k, r in {**RATES, "raw": RAW_RATE}.items()}
    received = {k: np.full(n, np.nan) for k, n in cap.items()}
    with tempfile.TemporaryDirectory() as tmp:
        sent_file = Path(tmp) / "sent.npz"
        child = subprocess.Popen([sys.executable, __file__, "--serve-child", str(seconds),
                                  str(sent_file)], stdout=subprocess.PIPE, text=True)
        ports = json.loads(child.stdout.readline())
        clients = _clients(ports)
        consumer = Consumer(clients, received, _recordings()[0])
        threading.Thread(target=_read_raw, args=(ports["raw"], received["raw"]),
                         daemon=True).start()
        for c in clients.values():
            c.start()
        consumer.thread.start()
        rss: list[tuple[float, float]] = []
        started = time.perf_counter()
        while child.poll() is None:
            rss.append((time.perf_counter() - started, _rss_mb()))
            time.sleep(1.0)
        totals = json.loads(child.stdout.readline() or "{}")
        time.sleep(0.5)  # the last messages in flight
        consumer.stop.set()
        consumer.thread.join(timeout=5)
        statuses = {k: c.status() for k, c in clients.items()}
        for c in clients.values():
            c.close()
        sent = dict(np.load(sent_file))
    return _report(seconds, sent, received, totals, consumer, statuses, rss)


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] == "--serve-child":
        serve_child(float(sys.argv[2]), Path(sys.argv[3]))
        return
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="soak length (≤ 600)")
    args = parser.parse_args()
    if not 0 < args.seconds <= 600:
        parser.error("--seconds must be in (0, 600]")
    conditions = Conditions()
    print(json.dumps(soak(args.seconds) | {"conditions": conditions.report()}))


if __name__ == "__main__":
    main()
