"""Pair configs: shipped TOML files and their typed model."""

from teleop.catalog import shipped_configs
from teleop.configs.config_model import PairConfigModel
from teleop.configs.pair_config import SCHEMA, PairConfig

__all__ = ["SCHEMA", "PairConfig", "PairConfigModel", "shipped_configs"]
