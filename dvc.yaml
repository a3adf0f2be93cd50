# Stage names begin with their pipeline: `dvc repro --glob 'droid-*'` runs one pipeline.
stages:
  droid-demo:
    cmd: python stages/droid_demo.py
    deps:
      - stages/droid_demo.py
      - src/realgap/droid/pipeline.py
      - src/realgap/sim
    params:
      - droid.demo
    outs:
      - data/droid/demo
  droid-measure:
    cmd: python stages/droid_measure.py
    deps:
      - stages/droid_measure.py
      - src/realgap/droid/pipeline.py
      - src/realgap/gap/reality.py
      - src/realgap/measurements
      - src/realgap/sim
      - data/droid/demo
    params:
      - droid.seed
      - droid.measure
    outs:
      - data/droid/measurements
  droid-identify:
    cmd: python stages/droid_identify.py
    deps:
      - stages/droid_identify.py
      - src/realgap/droid/pipeline.py
      - src/realgap/gap
      - src/realgap/measurements
      - src/realgap/effects
      - src/realgap/sim
      - data/droid/measurements
    params:
      - droid.seed
      - droid.identify
      - droid.model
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
      - src/realgap/droid
      - src/realgap/gap
      - data/droid/measurements
      - models/droid
      - reports/droid/identify.json
      - reports/droid/identify_trace.csv
    params:
      - droid.model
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
      - src/realgap/droid/transfer.py
      - src/realgap/gap/spec.py
      - models/droid
      - reports/droid/evaluate.json
    params:
      - droid.model
      - droid.measure.variants
      - droid.policy.unidentified_widen
    outs:
      - models/droid_methods
  droid-train:
    cmd: python stages/droid_train.py
    deps:
      - stages/droid_train.py
      - src/realgap/droid/env.py
      - src/realgap/droid/policy.py
      - src/realgap/droid/transfer.py
      - src/realgap/droid/figures.py
      - src/realgap/sim
      - src/realgap/effects
      - src/realgap/gap/spec.py
      - models/droid_methods
    params:
      - droid.seed
      - droid.measure.noise
      - droid.policy
    outs:
      - models/droid_policies
      - reports/droid/learning_curves.csv:
          cache: true
      - reports/droid/train/learning_curves.png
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
      - src/realgap/droid/tables.py
      - src/realgap/droid/figures.py
      - src/realgap/sim
      - src/realgap/gap/reality.py
      - models/droid_methods
      - models/droid_policies
    params:
      - droid.seed
      - droid.measure.noise
      - droid.policy
    outs:
      - reports/droid/table_5_2.md
      - reports/droid/transfer/fig5_6_angles.png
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
  - reports/droid/transfer/fig5_6_angles.png
