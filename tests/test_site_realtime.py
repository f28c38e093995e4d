"""``teleop site --nice/--realtime``: the policy is taken as soon as the flags are checked.

The config, the robots and the kernels then load at the new policy (a site's start-up on a
loaded machine); a refusal (no root or CAP_SYS_NICE) is one line, exit 2, nothing written.
"""

from __future__ import annotations

import os

import pytest

from teleop.cli import site_command
from teleop.cli.main import main
from teleop.errors import ConfigError

SLAVE = ["site", "slave", "paper", "--listen", "0", "--realtime", "10"]


def test_the_policy_is_taken_before_the_config_and_the_scenario_are_built(monkeypatch, tmp_path):
    calls = []
    monkeypatch.setattr(site_command, "_renice", lambda n: calls.append("nice"))
    monkeypatch.setattr(site_command, "_realtime", lambda p: calls.append(f"realtime {p}"))
    real_config = site_command._site_config

    def config(args):
        calls.append("config")
        return real_config(args)

    def scenario(config):
        calls.append("scenario")
        raise ConfigError("stop here")

    monkeypatch.setattr(site_command, "_site_config", config)
    monkeypatch.setattr(site_command.Scenario, "from_config", staticmethod(scenario))
    assert main([*SLAVE, "--out", str(tmp_path / "x")]) == 2
    assert calls == ["nice", "realtime 10", "config", "scenario"]


def test_a_refused_realtime_policy_is_one_line_exit_2_and_nothing_built(
    monkeypatch, capsys, tmp_path
):
    def refuse(pid, policy, param):
        raise PermissionError(1, "Operation not permitted")

    def scenario(config):
        raise AssertionError("the scenario was built after a refused --realtime")

    monkeypatch.setattr(os, "sched_setscheduler", refuse, raising=False)
    monkeypatch.setattr(site_command.Scenario, "from_config", staticmethod(scenario))
    assert main([*SLAVE, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "teleop site: error: --realtime 10: Operation not permitted; it needs Linux and root "
        "or CAP_SYS_NICE, or drop --realtime"
    ]
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize("priority", ["0", "100"])
def test_a_realtime_priority_out_of_range_is_refused_before_the_config_is_read(
    priority, monkeypatch, capsys, tmp_path
):
    def config(args):
        raise AssertionError("the config was read before --realtime was checked")

    monkeypatch.setattr(site_command, "_site_config", config)
    argv = [*SLAVE[:-1], priority, "--out", str(tmp_path / "x")]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"teleop site: error: --realtime {priority}: give a priority in 1 .. 99"]
