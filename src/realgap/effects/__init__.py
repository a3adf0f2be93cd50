"""Catalogue of physical and sensor effects (see `realgap effects list`)."""

from realgap.effects.base import Effect, Param
from realgap.effects.catalogue import ARM_JOINTS, CATALOGUE, get_effect

__all__ = ["ARM_JOINTS", "CATALOGUE", "Effect", "Param", "get_effect"]
