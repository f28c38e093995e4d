"""The packet layout (docs/network.md, section 2).

Version 2 of the wire layout: a 40-byte header (the session's two halves after the value
count) and a 16-byte tag after the payload; the offsets below are that layout's (version 1
had a 24-byte header and no tag).
"""

import hmac
import struct

import numpy as np
import pytest

from teleop.errors import TeleopError
from teleop.link import Packet, PacketError, PacketLayout

LAYOUT = PacketLayout(kind=3, fields=(("x", 3), ("v", 3), ("M", 9), ("E_in", 1)))


def _packet(seed=0):
    rng = np.random.default_rng(seed)
    return LAYOUT.compose(
        41, 12.345, x=rng.normal(size=3), v=rng.normal(size=3), M=rng.normal(size=9), E_in=0.7
    )


def test_pack_unpack_round_trip_is_bit_exact():
    p = _packet()
    q = LAYOUT.unpack(LAYOUT.pack(p))
    assert q.seq == p.seq and q.stamp == p.stamp
    assert q.payload.tobytes() == p.payload.tobytes()
    assert len(LAYOUT.pack(p)) == LAYOUT.nbytes == 40 + 8 * 16 + 16


def test_packed_header_follows_the_documented_offsets():
    key = bytes(range(32))
    data = LAYOUT.pack(_packet(), (0xA1B2, 0xC3D4), key)
    assert data[:4] == b"TLNK"
    assert data[4] == 2 and data[5] == 3
    assert struct.unpack_from("<H", data, 6)[0] == 16
    assert struct.unpack_from("<QQ", data, 8) == (0xA1B2, 0xC3D4)  # the session's halves
    assert struct.unpack_from("<Q", data, 24)[0] == 41
    assert struct.unpack_from("<d", data, 32)[0] == 12.345
    values = struct.unpack_from("<16d", data, 40)
    np.testing.assert_array_equal(values, _packet().payload)
    # the tag: HMAC-SHA256 of everything before it, its first 16 bytes
    assert data[168:] == hmac.digest(key, data[:168], "sha256")[:16] and len(data) == 184


def test_fields_are_read_back_by_name():
    p = _packet()
    np.testing.assert_array_equal(LAYOUT.field(p, "M"), p.payload[6:15])
    assert LAYOUT.field(p, "E_in")[0] == 0.7


@pytest.mark.parametrize(
    "mutate, words",
    [
        (lambda b: b"XXXX" + b[4:], "magic"),
        (lambda b: b[:4] + bytes([1]) + b[5:], "version"),
        (lambda b: b[:5] + bytes([9]) + b[6:], "kind"),
        (lambda b: b[:-8], "bytes"),
        (lambda b: b[:10], "header"),
        (lambda b: b + b"\0", "bytes"),
    ],
)
def test_unpack_rejects_wrong_bytes_with_a_packet_error(mutate, words):
    with pytest.raises(PacketError, match=words):
        LAYOUT.unpack(mutate(LAYOUT.pack(_packet())))
    assert issubclass(PacketError, TeleopError)


def test_compose_names_missing_unknown_and_misshapen_fields():
    with pytest.raises(PacketError, match="missing.*'E_in'"):
        LAYOUT.compose(0, 0.0, x=np.zeros(3), v=np.zeros(3), M=np.zeros(9))
    with pytest.raises(PacketError, match="unknown.*'w'"):
        LAYOUT.compose(0, 0.0, x=np.zeros(3), v=np.zeros(3), M=np.zeros(9), E_in=0, w=1)
    with pytest.raises(PacketError, match="'v' has shape"):
        LAYOUT.compose(0, 0.0, x=np.zeros(3), v=np.zeros(2), M=np.zeros(9), E_in=0)


def test_layouts_with_duplicate_names_or_bad_kind_are_refused():
    with pytest.raises(PacketError):
        PacketLayout(0, (("a", 1), ("a", 2)))
    with pytest.raises(PacketError):
        PacketLayout(256, (("a", 1),))


def test_packet_is_a_plain_named_tuple():
    p = Packet(1, 0.5, np.ones(2))
    seq, stamp, payload = p
    assert (seq, stamp) == (1, 0.5) and payload.shape == (2,)
