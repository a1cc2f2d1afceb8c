"""`live:` source addresses: which device, over which transport, where.

A scenario config or CLI flag that takes a recording also takes one of these, so the
same field can name a file or a device:

    live:glove://127.0.0.1:7001            Axis Neuron BVH broadcast over TCP (its default)
    live:glove+udp://127.0.0.1:7001        the same over UDP (the client binds the port)
    live:glove://127.0.0.1:7001?skeleton=header.bvh    rebuild frames against that header
    live:leap://127.0.0.1:6437/v6.json     Leap service WebSocket, JSON protocol v6
    live:myo://127.0.0.1:7100              timestamped 8-channel EMG lines over TCP
    live:camera://0                        OpenCV device index 0
    live:camera:rtsp://host/stream         any URL (or a video file path) OpenCV opens

Host and port may be left out (`live:glove`, `live:leap`): the host is then the loopback
address and the port the device's usual one. Nothing defaults to a public interface; a
remote host is used only when the address names it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from urllib.parse import parse_qsl, urlsplit

from common.errors import UserError, choices_message

PREFIX = "live:"
LOOPBACK = "127.0.0.1"
#: device → (default port, default path); Axis Neuron's BVH TCP port is 7001, the Leap
#: service listens on 6437; Myo has no standard network port, 7100 is ours.
DEFAULTS: dict[str, tuple[int, str]] = {
    "glove": (7001, ""),
    "leap": (6437, "/v6.json"),
    "myo": (7100, ""),
}
TRANSPORTS = {"glove": ("tcp", "udp"), "leap": ("ws",), "myo": ("tcp",)}
DEVICES = (*DEFAULTS, "camera")


@dataclass(frozen=True)
class LiveAddress:
    """A parsed `live:` address. `target` is the OpenCV argument for a camera."""

    device: str
    transport: str = "tcp"
    host: str = LOOPBACK
    port: int = 0
    path: str = ""
    options: dict[str, str] = field(default_factory=dict)
    target: int | str | None = None

    def __str__(self) -> str:
        if self.device == "camera":
            return f"{PREFIX}camera:{self.target}"
        scheme = self.device if self.transport in ("tcp", "ws") else \
            f"{self.device}+{self.transport}"
        return f"{PREFIX}{scheme}://{self.host}:{self.port}{self.path}"

    @property
    def url(self) -> str:
        """`ws://host:port/path` for the Leap WebSocket."""
        return f"ws://{self.host}:{self.port}{self.path}"


def is_live(source: object) -> bool:
    return isinstance(source, str) and source.startswith(PREFIX)


def parse_address(source: str) -> LiveAddress:
    """Parse a `live:` address; anything malformed is a `UserError` quoting it."""
    if not is_live(source):
        raise UserError(f"{source!r} is not a live address (it must start with {PREFIX!r})")
    rest = source[len(PREFIX):]
    scheme, sep, tail = rest.partition(":")
    device, _, transport = scheme.partition("+")
    if device not in DEVICES:
        raise UserError(f"{source!r}: " + choices_message("live device", device, DEVICES))
    if device == "camera":
        return _camera(source, tail if sep else "")
    allowed = TRANSPORTS[device]
    transport = transport or allowed[0]
    if transport not in allowed:
        raise UserError(f"{source!r}: " + choices_message(f"{device} transport", transport,
                                                           allowed))
    port, path = DEFAULTS[device]
    if not sep:
        return LiveAddress(device, transport, LOOPBACK, port, path)
    if not tail.startswith("//"):
        raise UserError(f"{source!r}: expected {PREFIX}{scheme}://HOST:PORT")
    parts = urlsplit(f"x:{tail}")
    try:
        given_port = parts.port
    except ValueError:
        raise UserError(f"{source!r}: the port must be a number from 1 to 65535") from None
    if given_port == 0:
        raise UserError(f"{source!r}: the port must be a number from 1 to 65535")
    options = dict(parse_qsl(parts.query, keep_blank_values=True))
    return LiveAddress(device, transport, parts.hostname or LOOPBACK, given_port or port,
                       parts.path or path, options)


def _camera(source: str, tail: str) -> LiveAddress:
    """`//N` is a device index; anything else is handed to OpenCV as a URL or path."""
    if not tail or tail == "//":
        return LiveAddress("camera", "opencv", target=0)
    if tail.startswith("//") and tail[2:].isdigit():
        return LiveAddress("camera", "opencv", target=int(tail[2:]))
    if tail.isdigit():
        return LiveAddress("camera", "opencv", target=int(tail))
    if tail.startswith("//"):
        raise UserError(f"{source!r}: expected {PREFIX}camera://INDEX or "
                        f"{PREFIX}camera:URL")
    return LiveAddress("camera", "opencv", target=tail)
