"""``teleop site master|slave CONFIG``: one site of the pair as its own process over UDP.

See docs/network.md: the packet layout, the watchdog, running the two sites on two machines.
Exit statuses: 0 done, 2 bad input (nothing written), 3 diverged, 4 peer lost (never came:
nothing written; lost for the peer timeout: the log so far is written), 5 outputs not written
in whole (the staged folder kept), 130 interrupted.
"""

from __future__ import annotations

import argparse
import os
import socket
import sys
from pathlib import Path

from teleop.cli import run_command
from teleop.cli.commands import add_command
from teleop.cli.output_folder import OutputFolder
from teleop.cli.run_command import add_set_option, config_from_args, write_run
from teleop.cli.site_link_flags import net_params, watchdog_params
from teleop.cli.stop_request import StopRequest
from teleop.configs.pair_config import PairConfig
from teleop.errors import ConfigError
from teleop.extras import require
from teleop.link.simulated_channel import JITTERS
from teleop.net.behind_schedule import behind_warning
from teleop.net.build import ROLES, NetParams, site_loop
from teleop.net.ros2_joint_states import JointStatePublisher
from teleop.net.site_loop import SiteRun
from teleop.net.udp_channel import UdpEndpoint
from teleop.simulation.scenario import Scenario
from teleop.sites.site_passivity import PASSIVITY

Peer = tuple[str, int] | None  # the peer's (host, port); None: answer whoever sends first


def add_parser(sub) -> None:
    """Register ``site`` on the sub-command parser."""
    p = add_command(sub, "site")
    p.add_argument("role", choices=ROLES, help="which site this process is")
    p.add_argument("config", help="a shipped config name (see 'teleop list') or a TOML file")
    p.add_argument("--peer", help="master: the slave site's HOST:PORT")
    p.add_argument("--listen", type=int, default=None, help="local UDP port (master: any)")
    p.add_argument("--host", default="0.0.0.0", help="local address to bind")
    p.add_argument(
        "--key-file",
        default=None,
        metavar="FILE",
        help="the link's secret (random bytes or hex, readable by its owner only; the same "
        "file at both sites): every packet is authenticated (docs/network.md, section 9)",
    )
    p.add_argument("--duration", type=float, default=None, help="run time [s]")
    p.add_argument("--out", default=None, help="output folder (default: a new one under runs/)")
    add_set_option(p)
    p.add_argument("--force", action="store_true", help="replace an earlier run in --out")
    p.add_argument(
        "--delay-ms",
        type=float,
        nargs="+",
        default=None,
        help="receive-side one-way delay [ms]: one value, or master->slave slave->master "
        "(default: the config's [link] table, else 0)",
    )
    p.add_argument("--jitter-ms", type=float, nargs="+", default=None, help="delay std [ms]")
    p.add_argument("--jitter", choices=JITTERS, default=None, help="jitter distribution")
    p.add_argument("--loss", type=float, nargs="+", default=None, help="loss probability")
    p.add_argument("--seed", type=int, default=None, help="seed of the impairments")
    p.add_argument("--passivity", choices=PASSIVITY, default=None, help="passivity layer")
    p.add_argument("--watchdog-ms", type=float, default=50.0, help="link lost after [ms]")
    p.add_argument("--fade-ms", type=float, default=20.0, help="master force fade [ms]")
    p.add_argument("--connect-timeout", type=float, default=10.0, help="wait for the peer [s]")
    p.add_argument("--peer-timeout", type=float, default=2.0, help="stop when lost for [s]")
    p.add_argument(
        "--nice",
        type=int,
        default=0,
        help="change the process priority by this nice increment (< 0: higher, needs "
        "root or CAP_SYS_NICE)",
    )
    p.add_argument(
        "--realtime",
        type=int,
        default=None,
        metavar="PRIORITY",
        help="run the loop under the SCHED_RR real-time policy at PRIORITY (1-99; needs root "
        "or CAP_SYS_NICE)",
    )
    p.add_argument(
        "--ros2",
        action="store_true",
        help="publish the arm's sensor_msgs/JointState on the ROS 2 topic "
        "/teleop/<site>/joint_states (DDS name rt/teleop/<site>/joint_states; Cyclone DDS, "
        "docs/network.md)",
    )
    p.add_argument(
        "--ros2-every", type=int, default=10, help="publish every N ticks (10: 100 Hz at 1 kHz)"
    )
    p.set_defaults(handler=run)


def _peer(text: str | None, role: str) -> Peer:
    if role == "slave":
        return None if text is None else _peer(text, "master")
    if text is None:
        raise ConfigError("teleop site master needs --peer HOST:PORT (the slave site's)")
    host, _, port = text.rpartition(":")
    if not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ConfigError(f"--peer {text!r} is not HOST:PORT; e.g. --peer 192.168.1.20:47001")
    return _ipv4(host, int(port), text), int(port)


def _ipv4(host: str, port: int, text: str) -> str:
    """The IPv4 address ``host`` names (the link is UDP over IPv4), resolved once, up front.

    Raises:
        ConfigError: an IPv6 address, or a name that does not resolve to an IPv4 address.
    """
    way_out = "give the peer's IPv4 address or host name, e.g. --peer 192.168.1.20:47001"
    if host.startswith("[") or ":" in host:
        raise ConfigError(f"--peer {text!r}: the link runs over IPv4, not IPv6; {way_out}")
    try:
        found = socket.getaddrinfo(host, port, socket.AF_INET, socket.SOCK_DGRAM)
    except (OSError, UnicodeError) as err:
        why = getattr(err, "strerror", None) or str(err)
        raise ConfigError(
            f"--peer {text!r}: the host {host!r} does not resolve to an IPv4 address ({why}); "
            f"{way_out}"
        ) from None
    return found[0][4][0]


def _run_defaults() -> dict:
    """The values ``teleop run`` gives its flags when they are not given."""
    parser = argparse.ArgumentParser(add_help=False)
    run_command.add_parser(parser.add_subparsers())
    return vars(parser.parse_args(["run"]))


def _renice(increment: int) -> None:
    """Raise or lower the process priority (a real-time loop on a shared machine)."""
    if increment == 0:
        return
    try:
        os.nice(increment)
    except OSError as err:
        raise ConfigError(
            f"--nice {increment}: {err.strerror}; a negative increment needs root or "
            "CAP_SYS_NICE, or drop --nice"
        ) from None


def _realtime(priority: int | None) -> None:
    """Put the process under the round-robin real-time policy (Linux)."""
    if priority is None:
        return
    if not 1 <= priority <= 99:
        raise ConfigError(f"--realtime {priority}: give a priority in 1 .. 99")
    try:
        os.sched_setscheduler(0, os.SCHED_RR, os.sched_param(priority))
    except (OSError, AttributeError) as err:
        why = getattr(err, "strerror", None) or "not supported here"
        raise ConfigError(
            f"--realtime {priority}: {why}; it needs Linux and root or CAP_SYS_NICE, or drop "
            "--realtime"
        ) from None


def _running(role: str):
    def say() -> None:
        print(f"teleop site {role}: the peer answered, running", flush=True)

    return say


class SiteRecord:
    """What ``write_run`` needs of a site's run: its config and its summary."""

    def __init__(self, scenario: Scenario, run: SiteRun, net: NetParams):
        self.config, self._run, self._net = scenario.config, run, net

    def summary(self, result) -> dict:
        """The site's summary: the loop's block, and where it diverged (``teleop merge``)."""
        c = self.config
        head = {
            "name": c["name"],
            "control_rate_hz": c["control_rate_hz"],
            "physics_rate_hz": c["physics_rate_hz"],
            "net": self._net.block(),
        }
        d = result.diverged
        diverged = None if d is None else {"time_s": d.time_s, "cause": d.cause}
        return head | self._run.summary | {"diverged": diverged}


def run(args: argparse.Namespace) -> int:
    """Check the inputs, wait for the peer, run, write the site's run folder."""
    peer = _checked_flags(args)
    _renice(args.nice)  # (first: the config, the robots and the kernels load at the new policy)
    _realtime(args.realtime)
    config = _site_config(args)
    config_file = Path(args.config) if Path(args.config).is_file() else None
    table = getattr(config.model, "link", None)
    here = None if config_file is None else config_file.parent  # a relative key_file's folder
    net = net_params(args, table, config["control_rate_hz"], here)
    folder = OutputFolder.check(args.out, f"{config['name']}-{args.role}", config_file, args.force)
    scenario = Scenario.from_config(config)
    outcome = _run_site(args, scenario, peer, net, float(config["duration_s"]))
    if outcome.result is None:
        print(f"teleop site {args.role}: {outcome.message}", file=sys.stderr)
        return outcome.status
    out = _write_site_run(folder, SiteRecord(scenario, outcome, net), outcome)
    _report(args.role, outcome, out)
    return outcome.status


def _checked_flags(args: argparse.Namespace) -> Peer:
    """Check the site's own flags before anything is built; return the peer's (host, port)."""
    if args.role == "slave" and args.listen is None:
        raise ConfigError("teleop site slave needs --listen PORT (where the master sends)")
    peer = _peer(args.peer, args.role)
    watchdog_params(args)
    if args.ros2_every < 1:
        raise ConfigError(f"--ros2-every {args.ros2_every}: give a number of ticks >= 1")
    if args.ros2:
        require("ros2", "teleop site --ros2")
    return peer


def _site_config(args: argparse.Namespace) -> PairConfig:
    """The config: ``teleop run``'s flag defaults, this command's link flags, ``[link]`` checked."""
    link_flags = dict.fromkeys(("delay_ms", "jitter_ms", "loss", "passivity"))
    config = config_from_args(argparse.Namespace(**(_run_defaults() | vars(args) | link_flags)))
    table = getattr(config.model, "link", None)
    if table is not None and table.controller_site == "master":
        raise ConfigError(
            'link.controller_site = "master" is only for simulated runs (teleop run): teleop '
            'site runs the controller at the slave site; set link.controller_site = "slave"'
        )
    for site in ("master", "slave") if table is not None else ():
        rate = getattr(table, f"{site}_control_rate_hz")
        if rate is not None:
            raise ConfigError(
                f"link.{site}_control_rate_hz = {rate:g} is only for simulated runs (teleop "
                "run): each teleop site runs at control_rate_hz; remove the key"
            )
    return config


def _run_site(
    args: argparse.Namespace, scenario: Scenario, peer: Peer, net: NetParams, duration_s: float
) -> SiteRun:
    """Open the UDP endpoint, wait for the peer, run for duration_s [s] (or to a stop, a loss)."""
    endpoint = UdpEndpoint(args.listen or 0, peer, args.host)
    try:
        loop = site_loop(args.role, scenario, endpoint, net)
        if args.ros2:
            loop.publisher = JointStatePublisher(args.role, loop.robot.joint_names, args.ros2_every)
        if net.key is None:  # one line: the sites still run (loopback), unauthenticated
            print(f"teleop site {args.role}: {unauthenticated(endpoint.port)}", flush=True)
        print(
            f"teleop site {args.role}: UDP port {endpoint.port}, waiting for the peer", flush=True
        )
        with StopRequest() as stop:
            return loop.run(duration_s, stop, on_start=_running(args.role))
    finally:
        endpoint.close()


def unauthenticated(port: int) -> str:
    """The line a site without a key prints."""
    return (
        f"the link is unauthenticated (no --key-file or [link] key_file): anyone who can reach "
        f"UDP port {port} can forge packets; give both sites a key beyond loopback "
        "(docs/network.md, section 9)"
    )


def _write_site_run(folder: OutputFolder, record: SiteRecord, outcome: SiteRun) -> Path:
    """Write the site's run folder (staged, then moved into place); return where it is.

    A stop signal while it is written is only noted: what the site ran is kept.
    """
    with StopRequest() as stop:
        stop.hold()
        out, _ = folder.write(
            lambda staging: write_run(record, outcome.result, staging, plots=False)
        )
    return out


def _report(role: str, outcome: SiteRun, out: Path) -> None:
    """Print the loop's figures (ticks, median period [ms], deadline misses) and how it ended.

    When more than 5 % of the ticks were late (run behind schedule, catching up) or missed
    their deadline, a warning on stderr says the loop fell behind real time and names
    ``--realtime`` (:func:`~teleop.net.behind_schedule.behind_warning`; docs/network.md,
    section 3: the loop and its late ticks).
    """
    loop_stats = outcome.summary["loop"]
    ticks, misses = loop_stats["ticks"], loop_stats["deadline_misses"]
    late = loop_stats.get("late_ticks", 0)
    print(
        f"teleop site {role}: {ticks} ticks, median period "
        f"{1e3 * loop_stats['median_period_s']:.3f} ms, {misses} deadline misses, {late} late "
        f"ticks; run in {out}"
    )
    warning = behind_warning(loop_stats)
    if warning is not None:
        print(f"teleop site {role}: warning: {warning}", file=sys.stderr)
    if outcome.message is not None:
        print(f"teleop site {role}: {outcome.message}; log kept in {out}", file=sys.stderr)
