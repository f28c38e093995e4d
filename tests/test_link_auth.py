"""The link's keys and tags (teleop.link.auth, docs/network.md §9)."""

import os

import pytest

from teleop.errors import ConfigError
from teleop.link.auth import (
    HELLO,
    KEY_MIN_BYTES,
    MASTER_TO_SLAVE,
    SLAVE_TO_MASTER,
    TAG_SIZE,
    LinkKeys,
    hkdf,
    read_key,
    tag,
    verified,
)

SECRET = bytes(range(32))


def _sealed(key: bytes, body: bytes = b"header and payload" * 10) -> bytes:
    return body + tag(key, body)


def test_hkdf_is_rfc_5869_with_the_modules_salt():
    import hashlib
    import hmac

    prk = hmac.new(b"teleop-link-v2", SECRET, hashlib.sha256).digest()
    t1 = hmac.new(prk, b"info" + b"\x01", hashlib.sha256).digest()
    t2 = hmac.new(prk, t1 + b"info" + b"\x02", hashlib.sha256).digest()
    assert hkdf(SECRET, b"info", 64) == t1 + t2


def test_a_tampered_byte_anywhere_is_refused():
    key = LinkKeys(SECRET).derive(MASTER_TO_SLAVE, 1, 2)
    data = _sealed(key)
    assert verified(key, data)
    for i in range(len(data)):
        bad = bytearray(data)
        bad[i] ^= 0x01
        assert not verified(key, bytes(bad)), f"byte {i}"


def test_another_key_direction_or_session_does_not_verify():
    keys = LinkKeys(SECRET)
    key = keys.derive(MASTER_TO_SLAVE, 1, 2)
    data = _sealed(key)
    for other in (
        LinkKeys(os.urandom(32)).derive(MASTER_TO_SLAVE, 1, 2),  # the wrong secret
        keys.derive(SLAVE_TO_MASTER, 1, 2),  # the other direction
        keys.derive(MASTER_TO_SLAVE, 1, 3),  # another session
        keys.derive(HELLO, 0, 0),
        keys.hello,
    ):
        assert other != key and not verified(other, data)


def test_without_a_secret_the_tags_are_public_but_still_catch_corruption():
    public, secret = LinkKeys(), LinkKeys(SECRET)
    assert not public.authenticated and secret.authenticated
    assert LinkKeys().derive(MASTER_TO_SLAVE, 1, 2) == public.derive(MASTER_TO_SLAVE, 1, 2)
    assert public.derive(MASTER_TO_SLAVE, 1, 2) != secret.derive(MASTER_TO_SLAVE, 1, 2)
    assert "SECRET" not in repr(secret) and repr(SECRET) not in repr(secret)
    assert len(tag(public.hello, b"x")) == TAG_SIZE


def test_a_short_secret_is_refused():
    with pytest.raises(ConfigError, match=f"at least {KEY_MIN_BYTES} bytes"):
        LinkKeys(b"short")


def _key_file(tmp_path, content: bytes, mode: int = 0o600):
    path = tmp_path / "key"
    path.write_bytes(content)
    path.chmod(mode)
    return path


def test_a_key_file_of_random_bytes_or_hex_is_read(tmp_path):
    raw = os.urandom(32)
    assert read_key(_key_file(tmp_path, raw)) == raw
    assert read_key(_key_file(tmp_path, raw.hex().encode() + b"\n")) == raw  # xxd -p, openssl


@pytest.mark.parametrize(
    "content, mode, words",
    [
        (os.urandom(32), 0o644, "readable or writable by group or others (mode 644)"),
        (os.urandom(32), 0o640, "(mode 640)"),
        (os.urandom(32), 0o602, "(mode 602)"),
        (b"", 0o600, "is empty"),
        (os.urandom(8), 0o600, "holds 8 bytes, fewer than 16"),
        (b"00ff" * 4, 0o600, "holds 8 bytes"),  # 16 hex digits: 8 bytes
        (os.urandom(5000), 0o600, "longer than 4096 bytes"),
    ],
)
def test_a_bad_key_file_is_one_line_that_says_how_to_make_one(tmp_path, content, mode, words):
    path = _key_file(tmp_path, content, mode)
    with pytest.raises(ConfigError) as err:
        read_key(path, "--key-file")
    line = str(err.value)
    assert "\n" not in line and line.startswith(f"--key-file {path}: ") and words in line
    assert f"head -c 32 /dev/urandom > {path} && chmod 600 {path}" in line


def test_a_missing_key_file_or_a_folder_is_refused(tmp_path):
    with pytest.raises(ConfigError, match="No such file.*head -c 32 /dev/urandom"):
        read_key(tmp_path / "nothing", "link.key_file")
    folder = tmp_path / "dir"
    folder.mkdir(mode=0o700)
    with pytest.raises(ConfigError, match="is not a regular file"):
        read_key(folder)
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo, 0o600)
    with pytest.raises(ConfigError, match="is not a regular file"):  # (never opened: no block)
        read_key(fifo)
