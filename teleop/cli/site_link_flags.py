"""What ``teleop site`` does besides the sockets, from its flags and the config's ``[link]``.

Each of ``--delay-ms``, ``--jitter-ms``, ``--jitter``, ``--loss``, ``--seed`` and
``--passivity`` overrides the table's key; the table's burst loss (Gilbert-Elliott) is applied
with the rest of the impairment on the receiving side, and its packet rate ``rate_hz`` by the
sender (docs/network.md). ``--key-file`` overrides ``key_file``: the link's secret.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from pydantic import ValidationError

from teleop.configs.link_config import LinkConfig
from teleop.errors import ConfigError
from teleop.link.auth import read_key
from teleop.link.simulated_channel import ChannelParams
from teleop.net.build import NetParams
from teleop.net.watchdog import WatchdogParams


def net_params(args: argparse.Namespace, table=None, control_rate_hz: float = 1000.0,
               config_dir: Path | None = None) -> NetParams:  # fmt: skip
    """The impairments, packet rate, passivity layer, watchdog and key: the flags, else the table.

    Args:
        args: The command's flags.
        table: The config's ``[link]`` table (a ``LinkConfig``), or None.
        control_rate_hz: The sites' control rate [Hz]: a ``rate_hz`` equal to it is no limit.
        config_dir: The config file's folder (a relative ``key_file`` is read from there).
    """
    delay = _directions(args.delay_ms, table, "delay_ms")
    jitter = _directions(args.jitter_ms, table, "jitter_ms")
    loss = _directions(args.loss, table, "loss")
    kind = _scalar(args.jitter, table, "jitter", "uniform")
    burst = None if table is None else table.burst_loss
    enter, leave = (0.0, 1.0) if burst is None else (burst.enter, burst.leave)
    rate = None if table is None or table.rate_hz == control_rate_hz else table.rate_hz
    params = [
        ChannelParams(1e-3 * delay[i], 1e-3 * jitter[i], kind, loss[i], enter, leave)
        for i in (0, 1)
    ]
    seed = _scalar(_checked(args.seed, "seed"), table, "seed", 0)
    passivity = _scalar(args.passivity, table, "passivity", "none")
    key = link_key(getattr(args, "key_file", None), table, config_dir)
    return NetParams(params[0], params[1], seed, passivity, watchdog_params(args), rate, key)


def link_key(flag: str | None, table, config_dir: Path | None = None) -> bytes | None:
    """The link's secret: ``--key-file``, else the table's ``key_file``, else None (no key).

    A relative ``key_file`` is read from the config file's folder (``config_dir``; None:
    the current one). A bad file is one line naming it (:func:`~teleop.link.auth.read_key`).
    """
    if flag is not None:
        return read_key(flag, "--key-file")
    name = None if table is None else table.key_file
    if name is None:
        return None
    path = Path(name).expanduser()
    if not path.is_absolute() and config_dir is not None:
        path = config_dir / path
    return read_key(path, "link.key_file")


def watchdog_params(args: argparse.Namespace) -> WatchdogParams:
    """The watchdog's thresholds from ``--watchdog-ms``, ``--fade-ms`` and the timeouts."""
    for name, value in (
        ("--watchdog-ms", args.watchdog_ms),
        ("--fade-ms", args.fade_ms),
        ("--connect-timeout", args.connect_timeout),
        ("--peer-timeout", args.peer_timeout),
    ):
        if not (math.isfinite(value) and value > 0):
            raise ConfigError(f"{name} = {value!r} must be a finite number > 0")
    return WatchdogParams(
        1e-3 * args.watchdog_ms,
        min(0.01, 0.2e-3 * args.watchdog_ms),
        1e-3 * args.fade_ms,
        args.peer_timeout,
        args.connect_timeout,
    )


def _directions(flag: list[float] | None, table, key: str) -> tuple[float, float]:
    """(master->slave, slave->master) from a flag's one or two values, or the table, or 0."""
    if flag is not None:
        if len(flag) not in (1, 2):
            raise ConfigError(f"{_flag(key)} takes one value or two (master->slave slave->master)")
        _checked(flag[0] if len(flag) == 1 else list(flag), key)
        return flag[0], flag[-1]
    if table is None:
        return 0.0, 0.0
    return table.direction(key, 0), table.direction(key, 1)


def _scalar(flag, table, key: str, default):
    """A flag's value, or the table's, or the default."""
    if flag is not None:
        return flag
    return default if table is None else getattr(table, key)


#: What each checked flag gives, in the flag's units (for its error line).
_MEANING = {
    "delay_ms": "a one-way delay in ms",
    "jitter_ms": "a delay standard deviation in ms",
    "loss": "a loss probability in [0, 1)",
    "seed": "an integer seed >= 0",
}
_BOUNDS = {"ge": ">=", "gt": ">", "le": "<=", "lt": "<"}  # pydantic's bound names


def _flag(key: str) -> str:
    return "--" + key.replace("_", "-")


def _checked(value, key: str):
    """``value`` if the ``[link]`` table would take it for ``key``, else a one-line error.

    The check is the table's own (:class:`~teleop.configs.link_config.LinkConfig`), so a
    flag and ``--set link.KEY=...`` refuse the same values; the line names the flag and its
    value as given (ms for the delays).
    """
    if value is None:
        return None
    try:
        LinkConfig.model_validate({key: value})
    except ValidationError as err:
        e = max(err.errors(include_url=False), key=lambda e: len(e["loc"]))
        shown = " ".join(f"{v:g}" for v in value) if isinstance(value, list) else f"{value:g}"
        index = e["loc"][-1]
        which = f"value {index + 1} " if isinstance(index, int) else ""
        need = f"{which}{_need(e)}; give {_MEANING[key]}"
        raise ConfigError(f"{_flag(key)} {shown}: {need}") from None
    return value


def _need(error: dict) -> str:
    """What a pydantic error asks for: ``must be >= 0``, ``must be a finite number``."""
    ctx = error.get("ctx") or {}
    for key, op in _BOUNDS.items():
        if key in ctx:
            return f"must be {op} {ctx[key]:g}"
    return error["msg"].removeprefix("Input ").replace("should", "must", 1)
