"""Dotted-key overrides (``--set``) into tables a config left out: they work as on a config
that has the table, and an unknown key lists the table's valid keys from the schema."""

from __future__ import annotations

import pytest

from teleop.configs import PairConfig
from teleop.configs.link_config import LinkConfig, TankConfig, TdpaConfig
from teleop.configs.overrides import with_changes
from teleop.errors import ConfigError


@pytest.fixture(scope="module")
def paper():
    config = PairConfig.load("paper")
    assert config["link"] is None  # the paper config has no [link] table
    return config


@pytest.mark.parametrize(
    "key, value",
    [
        ("link.tank.initial_J", 0.01),
        ("link.tdpa.damping_force_max", 3.0),
        ("link.delay_ms", [5.0, 7.0]),
        ("link.burst_loss.enter", 0.1),
    ],
)
def test_a_key_into_the_absent_link_table_works_as_on_a_config_with_it(paper, key, value):
    changes = {key: value} | ({"link.burst_loss.leave": 0.5} if "burst" in key else {})
    made = paper.with_overrides(changes)
    delayed = PairConfig.load("paper_delayed").with_overrides(changes)
    section, *path = key.split(".")
    got, expected = made[section], delayed[section]
    for part in path:
        got, expected = got[part], expected[part]
    assert got == expected == value
    rest = {k: v for k, v in made["link"].items() if k != path[0]}
    assert rest == {k: v for k, v in LinkConfig().model_dump().items() if k != path[0]}


def test_the_created_link_table_keeps_its_sub_tables_defaults(paper):
    made = paper.with_overrides({"link.tank.initial_J": 0.02})
    assert made["link"]["tank"] == TankConfig(initial_J=0.02).model_dump()
    assert made["link"]["tdpa"] == TdpaConfig().model_dump()


def test_a_bad_value_into_the_absent_table_is_checked_by_the_model(paper):
    with pytest.raises(ConfigError, match="link.tank.initial_J must not exceed max_J"):
        paper.with_overrides({"link.tank.initial_J": 1.0})


@pytest.mark.parametrize(
    "key, message",
    [
        ("link.bogus", "no 'bogus' in [link]; valid keys: 'delay_ms', 'jitter_ms'"),
        ("link.tank.bogus", "no 'bogus' in [link.tank]; valid keys: 'initial_J', 'low_J'"),
        ("link.tdpa.bogus", "no 'bogus' in [link.tdpa]; valid keys: 'damping_max'"),
        ("link.delay_ms.x", "link.delay_ms is a value, not a table"),
    ],
)
def test_an_unknown_key_of_an_absent_table_lists_the_schemas_keys(paper, key, message):
    with pytest.raises(ConfigError) as err:
        paper.with_overrides({key: 1.0})
    assert message in str(err.value)
    assert not str(err.value).rstrip().endswith("valid keys:")


def test_an_unknown_key_of_an_empty_table_names_the_schemas_keys():
    data = {"link": {}}  # a table of no keys in the data: the schema still knows them
    with pytest.raises(ConfigError, match="valid keys: 'delay_ms'"):
        with_changes(data, {"link.bogus": 1})


def test_without_a_schema_a_created_table_takes_any_key():
    out = with_changes({"a": None}, {"a.x": 1, "a.y": 2}, schema=None)
    assert out == {"a": {"x": 1, "y": 2}}
