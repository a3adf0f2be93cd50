"""DVC stage bottleneck-ppo: the PPO baseline per task (no demonstration)."""

from _common import folder, params

from realgap.bottleneck.pipeline import stage_ppo

if __name__ == "__main__":
    stage_ppo(params("bottleneck-ppo"), folder("models", "bottleneck", "ppo"), folder("reports", "bottleneck"))
