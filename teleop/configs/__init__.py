"""Pair configs: shipped TOML files and their typed model."""

from teleop.configs.config_model import PairConfigModel
from teleop.configs.pair_config import SCHEMA, PairConfig, shipped_configs

__all__ = ["SCHEMA", "PairConfig", "PairConfigModel", "shipped_configs"]
