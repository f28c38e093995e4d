"""The link's keys and packet tags: HMAC-SHA256 from the standard library (docs/network.md).

The user gives a secret of random bytes (``teleop site ... --key-file FILE`` or
``[link] key_file``). Per-session, per-direction MAC keys are derived from it with HKDF
(RFC 5869, SHA-256): the salt is fixed, the info names the direction and holds both session
halves, so that a packet of one direction or of another session never verifies in another.
A packet's tag is HMAC-SHA256 over everything before it (header and payload), truncated to
16 bytes, and compared in constant time (:func:`hmac.compare_digest`).

Without a secret the same derivation runs from a public all-zero secret: the tags then catch
corrupted datagrams and a site started with a key talking to one without, but anyone can
forge them (the sites print that the link is unauthenticated).
"""

from __future__ import annotations

import hmac
import os
import stat
import string
from pathlib import Path

TAG_SIZE = 16  # bytes of HMAC-SHA256 kept in a packet (128 bits)
KEY_MIN_BYTES = 16  # shortest secret taken (128 bits)
KEY_MAX_BYTES = 4096  # longest key file read [bytes]
_SALT = b"teleop-link-v2"
_PUBLIC_SECRET = bytes(32)  # the secret of an unauthenticated link (known to everyone)
_HASH = "sha256"

#: Directions of the link, as the labels of their derived keys.
HELLO, MASTER_TO_SLAVE, SLAVE_TO_MASTER = b"hello", b"master->slave", b"slave->master"


def make_key_hint(path: str) -> str:
    """How to make a key file at ``path`` (for the error lines)."""
    return f"make one with: head -c 32 /dev/urandom > {path} && chmod 600 {path}"


def read_key(path: str | os.PathLike, name: str = "--key-file") -> bytes:
    """The secret in a key file: raw random bytes, or the same as hex digits.

    Args:
        path: The key file.
        name: How the user gave it (``--key-file``, ``link.key_file``), for the error line.

    Raises:
        ConfigError: The file is missing, not a regular file, readable or writable by group
            or others, empty, too long or shorter than KEY_MIN_BYTES bytes (one line that
            names the file and says how to make one).
    """
    from teleop.errors import ConfigError

    shown = str(path)
    try:
        info = os.stat(path)
    except OSError as err:
        raise ConfigError(f"{name} {shown}: {err.strerror}; {make_key_hint(shown)}") from None
    why = _unfit(info)
    if why is None:
        secret = _decoded(_read(Path(path), info))
        if len(secret) < KEY_MIN_BYTES:
            why = f"holds {len(secret)} bytes, fewer than {KEY_MIN_BYTES}"
    if why is not None:
        raise ConfigError(f"{name} {shown}: {why}; {make_key_hint(shown)}")
    return secret


def _unfit(info: os.stat_result) -> str | None:
    """Why a key file's kind, mode or size is refused (None: fine)."""
    if not stat.S_ISREG(info.st_mode):
        return "is not a regular file"
    if info.st_mode & 0o077:
        mode = stat.S_IMODE(info.st_mode)
        return f"is readable or writable by group or others (mode {mode:o}), only its owner may"
    if info.st_size == 0:
        return "is empty"
    if info.st_size > KEY_MAX_BYTES:
        return f"is longer than {KEY_MAX_BYTES} bytes"
    return None


def _read(path: Path, info: os.stat_result) -> bytes:
    with open(path, "rb") as f:
        return f.read(min(info.st_size, KEY_MAX_BYTES))


def _decoded(data: bytes) -> bytes:
    """Hex digits (whitespace ignored) as their bytes, any other content as it is."""
    text = b"".join(data.split())
    if text and len(text) % 2 == 0 and all(chr(c) in string.hexdigits for c in text):
        return bytes.fromhex(text.decode())
    return data


def hkdf(secret: bytes, info: bytes, length: int = 32) -> bytes:
    """HKDF-SHA256 (RFC 5869) of ``secret`` with this module's salt: ``length`` bytes."""
    prk = hmac.digest(_SALT, secret, _HASH)
    out, block, counter = b"", b"", 1
    while len(out) < length:
        block = hmac.digest(prk, block + info + bytes([counter]), _HASH)
        out += block
        counter += 1
    return out[:length]


class LinkKeys:
    """The secret of a link, and the MAC keys derived from it.

    Args:
        secret: The user's secret (at least KEY_MIN_BYTES bytes), or None: unauthenticated.
    """

    def __init__(self, secret: bytes | None = None):
        if secret is not None and len(secret) < KEY_MIN_BYTES:
            from teleop.errors import ConfigError

            raise ConfigError(f"a link key needs at least {KEY_MIN_BYTES} bytes")
        self.authenticated = secret is not None
        self._secret = _PUBLIC_SECRET if secret is None else bytes(secret)
        self.hello = self.derive(HELLO, 0, 0)

    def __repr__(self) -> str:
        return f"LinkKeys(authenticated={self.authenticated})"  # never the secret

    def derive(self, direction: bytes, master_half: int, slave_half: int) -> bytes:
        """The MAC key of one direction of the session (master_half, slave_half)."""
        info = b"teleop link key|" + direction + b"|"
        info += master_half.to_bytes(8, "little") + slave_half.to_bytes(8, "little")
        return hkdf(self._secret, info)


def tag(key: bytes, body: bytes) -> bytes:
    """The TAG_SIZE-byte tag of ``body`` under ``key``."""
    return hmac.digest(key, body, _HASH)[:TAG_SIZE]


def verified(key: bytes, data: bytes) -> bool:
    """Whether ``data`` ends with the tag of the bytes before it under ``key``."""
    body = memoryview(data)[:-TAG_SIZE]
    return hmac.compare_digest(hmac.digest(key, body, _HASH)[:TAG_SIZE], data[-TAG_SIZE:])
