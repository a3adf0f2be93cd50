"""Physical and sensor effects: what an effect is (`base`) and factories tasks build their catalogues from (`library`)."""

from realgap.effects.base import Effect, Param

__all__ = ["Effect", "Param"]
