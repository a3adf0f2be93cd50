"""The learner harness every pipeline shares.

  envs           registry: environment id -> (default config, env class, batched vector class)
  door           the door-opening task (thesis §5.2.3), the plain per-environment reference
  vector         a Gymnasium VectorEnv stepping all simulations in one `mujoco.batch` call
  door_vector    the door task on it, observations and rewards vectorised in numpy
  randomisation  domain randomisation over any env that exposes `model_spec` and `set_parameters`
  algorithms     stable-baselines3 algorithm registry, `train(config) -> (policy, curve)`, save/load
  evaluate       task-agnostic evaluation: success, return, length, the env's declared info keys

Import the submodules you need; nothing is registered by importing this package.
"""
