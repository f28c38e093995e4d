"""Pair configs: shipped TOML files and their schema."""

from teleop.configs.pair_config import SCHEMA, PairConfig, shipped_configs

__all__ = ["SCHEMA", "PairConfig", "shipped_configs"]
