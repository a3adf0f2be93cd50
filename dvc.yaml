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
