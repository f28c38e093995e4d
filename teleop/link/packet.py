"""Packets that cross the link, and their one fixed binary layout (docs/network.md).

A packet carries a sequence number, the sender's time stamp and a flat payload of
float64 values. A :class:`PacketLayout` names the payload's vectors and their sizes, and
packs a packet into bytes (the simulated link hands packets over as they are; a socket
carries these bytes):

    offset    size  type      field
    0         4     bytes     magic b"TLNK"
    4         1     uint8     version (2)
    5         1     uint8     kind (which layout: master state, slave force, ...)
    6         2     uint16    count: number of float64 values in the payload
    8         8     uint64    master's session half (random, chosen by the master)
    16        8     uint64    slave's session half (random, chosen by the slave; 0 in a hello)
    24        8     uint64    sequence number
    32        8     float64   sender's time stamp [s]
    40        8 n   float64   payload, the layout's vectors in order
    40 + 8 n  16    bytes     tag: HMAC-SHA256 of the bytes before it, truncated
                              (:mod:`teleop.link.auth`)

All little-endian, no padding: ``struct`` format ``"<4sBBHQQQd"``, then ``"<{n}d"``, then
the tag. Version 1 (no session, no tag) is refused as ``wrong_version``.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from teleop.errors import TeleopError, listing
from teleop.link.auth import TAG_SIZE, tag

MAGIC = b"TLNK"
VERSION = 2  # 2: session halves and the tag (docs/network.md, section 2)
HEADER = struct.Struct("<4sBBHQQQd")
NO_SESSION = (0, 0)  # the session halves of a packet outside a session


class PacketError(TeleopError):
    """Bytes that are not a packet of the expected layout (magic, version, kind, size)."""


class Packet(NamedTuple):
    """One packet.

    Attributes:
        seq: Sequence number (the sender counts up from 0).
        stamp: Sender's clock when it sent the packet [s].
        payload: The layout's vectors, concatenated (n,) float64.
    """

    seq: int
    stamp: float
    payload: np.ndarray


@dataclass(frozen=True)
class PacketLayout:
    """Names and sizes of a packet's payload vectors, and their binary form.

    Args:
        kind: Layout identifier written in the header (0 .. 255).
        fields: ``(name, size)`` pairs in payload order.
    """

    kind: int
    fields: tuple[tuple[str, int], ...]
    _slices: dict[str, slice] = field(init=False, repr=False, compare=False)
    _size: int = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        if not 0 <= self.kind <= 255:
            raise PacketError(f"packet kind {self.kind} is out of range; use 0 .. 255")
        names = [name for name, _ in self.fields]
        if len(set(names)) != len(names) or any(size < 0 for _, size in self.fields):
            raise PacketError(f"packet fields {self.fields!r} need unique names, sizes >= 0")
        object.__setattr__(self, "_size", sum(size for _, size in self.fields))
        if self._size > 0xFFFF:
            raise PacketError(f"packet payload of {self.size} values is over 65535")
        slices, start = {}, 0
        for name, size in self.fields:
            slices[name] = slice(start, start + size)
            start += size
        object.__setattr__(self, "_slices", slices)

    @property
    def size(self) -> int:
        """Number of float64 values in the payload."""
        return self._size

    @property
    def sizes(self) -> dict[str, int]:
        """The number of values of each named vector."""
        return dict(self.fields)

    @property
    def nbytes(self) -> int:
        """Size of a packed packet [bytes]: header, payload and tag."""
        return HEADER.size + 8 * self.size + TAG_SIZE

    def slices(self) -> dict[str, slice]:
        """Where each named vector sits in the payload."""
        return dict(self._slices)

    def compose(self, seq: int, stamp: float, **vectors) -> Packet:
        """A packet from named vectors or arrays (every field given, each of its size).

        Arrays are flattened in C order (a matrix field is its rows one after the other).
        """
        if len(vectors) != len(self.fields) or not all(n in vectors for n, _ in self.fields):
            self._refuse_names(vectors)
        payload = np.empty(self.size)
        for name, size in self.fields:
            value = vectors[name]
            if np.size(value) != size:
                shape = np.shape(value)
                raise PacketError(f"packet field {name!r} has shape {shape}, needs {size} values")
            payload[self._slices[name]] = np.ravel(value)
        return Packet(int(seq), float(stamp), payload)

    def packet(self, seq: int, stamp: float, payload: np.ndarray) -> Packet:
        """A packet from a payload already in the layout's order (only its size is checked)."""
        if payload.shape != (self._size,):
            raise PacketError(f"payload of {payload.shape} does not fit ({self._size},)")
        return Packet(seq, stamp, payload)

    def _refuse_names(self, vectors: dict) -> None:
        missing = [name for name, _ in self.fields if name not in vectors]
        extra = sorted(set(vectors) - {name for name, _ in self.fields})
        valid = listing(name for name, _ in self.fields)
        raise PacketError(f"packet fields missing {missing}, unknown {extra}; fields: {valid}")

    def field(self, packet: Packet, name: str) -> np.ndarray:
        """The named vector of a packet (a view into its payload)."""
        return packet.payload[self._slices[name]]

    def split(self, packet: Packet) -> dict[str, np.ndarray]:
        """All named vectors of a packet (views into its payload)."""
        payload = packet.payload
        return {name: payload[sl] for name, sl in self._slices.items()}

    def pack(
        self, packet: Packet, session: tuple[int, int] = NO_SESSION, key: bytes | None = None
    ) -> bytes:
        """The packet as bytes (layout in the module docstring).

        Args:
            packet: The packet.
            session: The (master, slave) session halves written in the header.
            key: The MAC key of the packet's direction; None writes a zero tag (tests).
        """
        if packet.payload.shape != (self.size,):
            raise PacketError(f"payload of {packet.payload.shape} does not fit ({self.size},)")
        body = (
            HEADER.pack(MAGIC, VERSION, self.kind, self.size, *session, packet.seq, packet.stamp)
            + np.ascontiguousarray(packet.payload, dtype="<f8").tobytes()
        )
        return body + (bytes(TAG_SIZE) if key is None else tag(key, body))

    def unpack(self, data: bytes) -> Packet:
        """A packet from bytes; :class:`PacketError` names what does not match.

        Only the layout is checked: the session and the tag are the receiver's
        (:mod:`teleop.link.session`).
        """
        if len(data) < HEADER.size:
            raise PacketError(f"packet of {len(data)} bytes is shorter than its header")
        magic, version, kind, count, _, _, seq, stamp = HEADER.unpack_from(data)
        if magic != MAGIC:
            raise PacketError(f"packet magic {magic!r} is not {MAGIC!r}")
        if version != VERSION:
            raise PacketError(f"packet version {version} is not supported; supported: {VERSION}")
        if kind != self.kind or count != self.size:
            raise PacketError(
                f"packet kind {kind} with {count} values does not match the layout "
                f"(kind {self.kind}, {self.size} values)"
            )
        if len(data) != self.nbytes:
            raise PacketError(f"packet of {len(data)} bytes, layout needs {self.nbytes}")
        payload = np.frombuffer(data, dtype="<f8", count=count, offset=HEADER.size)
        return Packet(seq, stamp, payload.astype(float))
