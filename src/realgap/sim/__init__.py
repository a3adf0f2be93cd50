"""Scenes, controllers and batched rollouts: the only hot path of realgap."""
