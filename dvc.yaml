# Stage names begin with their pipeline: `dvc repro --glob 'droid-*'` runs one pipeline.
#
# Each stage declares, leaf by leaf, the params.yaml keys and the code it reads, and nothing else:
# the stage scripts hand the stage function a realgap.params.ParamsView of exactly this `params:`
# list (reading anything else raises), and tests/test_stages.py runs every stage that way.
# Parallelism settings (realgap.params.EXECUTION_ONLY: droid.policy.workers,
# droid.identify.nthread) change no result and are readable undeclared, so they re-run nothing.
# Plumbing that changes no value (realgap/io.py, params.py, tracking.py) is not a dependency.
# Every stage that simulates reads the scene through sim, spec, effects and the task registry.
stages:
  droid-demo:
    cmd: python stages/droid_demo.py
    deps:
      - stages/droid_demo.py
      - src/realgap/droid/collect.py
      - src/realgap/droid/datasets.py
      - src/realgap/sim
      - src/realgap/tasks
    params:
      - droid.demo
    outs:
      - data/droid/demo
  droid-measure:
    cmd: python stages/droid_measure.py
    deps:
      - stages/droid_measure.py
      - src/realgap/droid/collect.py
      - src/realgap/droid/datasets.py
      - src/realgap/gap/reality.py
      - src/realgap/measurements
      - src/realgap/sim
      - src/realgap/spec.py
      - src/realgap/effects
      - src/realgap/tasks
      - data/droid/demo
    params:
      - droid.seed
      - droid.measure
      - droid.demo.start_pose      # which demonstration each dataset replays
      - droid.demo.validation_pose
    outs:
      - data/droid/measurements
  # Its per-dataset cost figure is an MLflow artefact only, not an output: figures.py is no dep.
  droid-identify:
    cmd: python stages/droid_identify.py
    deps:
      - stages/droid_identify.py
      - src/realgap/droid/identification.py
      - src/realgap/droid/datasets.py
      - src/realgap/gap
      - src/realgap/measurements
      - src/realgap/effects
      - src/realgap/sim
      - src/realgap/spec.py
      - src/realgap/tasks
      - data/droid/measurements
    params:
      - droid.seed
      - droid.identify
      - droid.model
      - droid.measure.variants     # the datasets identified
    outs:
      - models/droid
      - reports/droid/identify_trace.csv:
          cache: true
    metrics:
      - reports/droid/identify.json:
          cache: true
  droid-evaluate:
    cmd: python stages/droid_evaluate.py
    deps:
      - stages/droid_evaluate.py
      - src/realgap/droid/evaluation.py
      - src/realgap/droid/datasets.py
      - src/realgap/droid/figures.py
      - src/realgap/droid/plotting.py
      - src/realgap/droid/tables.py
      - src/realgap/gap
      - src/realgap/measurements
      - src/realgap/effects
      - src/realgap/sim
      - src/realgap/spec.py
      - src/realgap/tasks
      - data/droid/measurements
      - models/droid
      - reports/droid/identify.json
      - reports/droid/identify_trace.csv
    params:
      - droid.model
      - droid.measure.variants
    outs:
      - reports/droid/figures
      - reports/droid/table_5_1.md
      - reports/droid/report.html
      - reports/droid/torque_before_after.csv:
          cache: true
    metrics:
      - reports/droid/evaluate.json:
          cache: true
  # The policies read only these specs, so an identification change that leaves the main
  # dataset's Phi* and identified parameters as they were retrains nothing.
  droid-methods:
    cmd: python stages/droid_methods.py
    deps:
      - stages/droid_methods.py
      - src/realgap/droid/methods.py
      - src/realgap/spec.py
      - src/realgap/effects
      - src/realgap/tasks
      - models/droid
      - reports/droid/evaluate.json
    params:
      - droid.model
      - droid.measure.variants
      - droid.policy.unidentified_widen
    outs:
      - models/droid_methods
  # Training reads the training settings only: evaluation settings (eval_runs, reality) and the
  # figures are droid-transfer's, so changing them re-runs no training.
  droid-train:
    cmd: python stages/droid_train.py
    deps:
      - stages/droid_train.py
      - src/realgap/droid/env.py
      - src/realgap/droid/policy.py
      - src/realgap/droid/training.py   # jobs, env_config, stage_train
      - src/realgap/droid/methods.py    # load_methods
      - src/realgap/rl
      - src/realgap/sim
      - src/realgap/effects
      - src/realgap/spec.py
      - src/realgap/tasks
      - models/droid_methods
    params:
      - droid.seed
      - droid.policy.seeds
      - droid.policy.knob_shifts
      - droid.policy.env
      - droid.policy.ppo
      - droid.policy.knob_offset_noise
      - droid.measure.noise.q          # the observation noise the policies train under
      - droid.measure.noise.dq
      - droid.measure.noise.tau
    outs:
      - models/droid_policies
      - reports/droid/learning_curves.csv:
          cache: true
    metrics:
      - reports/droid/train.json:
          cache: true
  droid-transfer:
    cmd: python stages/droid_transfer.py
    deps:
      - stages/droid_transfer.py
      - src/realgap/droid/env.py
      - src/realgap/droid/policy.py
      - src/realgap/droid/transfer.py
      - src/realgap/droid/training.py
      - src/realgap/droid/methods.py
      - src/realgap/droid/tables.py
      - src/realgap/droid/policy_figures.py
      - src/realgap/droid/plotting.py
      - src/realgap/rl
      - src/realgap/sim
      - src/realgap/effects
      - src/realgap/spec.py
      - src/realgap/tasks
      - src/realgap/gap/reality.py
      - models/droid_methods
      - models/droid_policies
      - reports/droid/learning_curves.csv
    params:
      - droid.seed
      - droid.policy.seeds
      - droid.policy.knob_shifts
      - droid.policy.env
      - droid.policy.knob_offset_noise
      - droid.policy.eval_runs
      - droid.policy.reality
      - droid.measure.noise.q
      - droid.measure.noise.dq
      - droid.measure.noise.tau
    outs:
      - reports/droid/table_5_2.md
      - reports/droid/transfer/fig5_6_angles.png
      - reports/droid/transfer/learning_curves.png
      - reports/droid/real_angles.csv:
          cache: true
    metrics:
      - reports/droid/transfer.json:
          cache: true
      - reports/droid/generalisation.json:
          cache: true

plots:
  - reports/droid/torque_before_after.csv:
      x: t
      y: [real, before, after]
      title: "Fig. 5.5a: joint torque, real vs simulated before/after identification"
  - reports/droid/identify_trace.csv:
      x: iteration
      y: cost_mean
      title: "Fig. 5.5c: mean cost per CMA-ES iteration"
  - reports/droid/figures/fig5_5b_mu_sigma.png
  - reports/droid/figures/fig5_4_poses.png
  - reports/droid/learning_curves.csv:
      x: timesteps
      y: success_rate
      title: "PPO learning curves: training success rate"
  - reports/droid/transfer/learning_curves.png
  - reports/droid/transfer/fig5_6_angles.png
