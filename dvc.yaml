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

  # ---- droid on held-out realities (issue 12; realgap.droid.heldout). Opt-in: foreach over
  # droid.heldout.realities / droid.heldout.run, both empty by default, so no stage exists then.
  droid-heldout-measure:
    foreach: ${droid.heldout.realities}
    do:
      cmd: python stages/droid_heldout.py measure ${item}
      deps:
        - stages/droid_heldout.py
        - src/realgap/droid/heldout.py
        - src/realgap/gap/reality.py
        - src/realgap/measurements
        - src/realgap/sim
        - src/realgap/spec.py
        - src/realgap/effects
        - src/realgap/tasks
        - data/droid/demo
      params:
        - droid.seed
        - droid.demo.start_pose
        - droid.measure.n_trials
        - droid.measure.noise
        - droid.measure.trial_jitter
        - droid.heldout.dev_seeds
        - droid.heldout.eval_seeds
      outs:
        - data/droid_heldout/${item}
  droid-heldout-identify:
    foreach: ${droid.heldout.realities}
    do:
      cmd: python stages/droid_heldout.py identify ${item}
      deps:
        - stages/droid_heldout.py
        - src/realgap/droid/heldout.py
        - src/realgap/droid/methods.py
        - src/realgap/gap
        - src/realgap/measurements
        - src/realgap/effects
        - src/realgap/sim
        - src/realgap/spec.py
        - src/realgap/tasks
        - data/droid_heldout/${item}
      params:
        - droid.seed
        - droid.identify
        - droid.model
        - droid.policy.unidentified_widen
        - droid.heldout.dev_seeds
        - droid.heldout.eval_seeds
        - droid.heldout.dev_variants
        - droid.heldout.model
        - droid.heldout.identify
      outs:
        - models/droid_heldout/${item}
      metrics:
        - reports/droid_heldout/${item}/identify.json:
            cache: true
  droid-heldout-train:
    foreach: ${droid.heldout.realities}
    do:
      cmd: python stages/droid_heldout.py train ${item}
      deps:
        - stages/droid_heldout.py
        - src/realgap/droid/heldout.py
        - src/realgap/droid/policy.py
        - src/realgap/droid/training.py
        - src/realgap/droid/env.py
        - src/realgap/rl
        - src/realgap/sim
        - src/realgap/effects
        - src/realgap/spec.py
        - src/realgap/tasks
        - models/droid_heldout/${item}
      params:
        - droid.seed
        - droid.policy.env
        - droid.policy.ppo
        - droid.policy.knob_offset_noise
        - droid.measure.noise.q
        - droid.measure.noise.dq
        - droid.measure.noise.tau
        - droid.heldout.policy.seeds
        - droid.heldout.policy.total_timesteps
        - droid.heldout.policy.gate
      outs:
        - models/droid_heldout_policies/${item}
  droid-heldout-dr:
    foreach: ${droid.heldout.run}
    do:
      cmd: python stages/droid_heldout.py dr ${item}
      deps:
        - stages/droid_heldout.py
        - src/realgap/droid/heldout.py
        - src/realgap/droid/policy.py
        - src/realgap/droid/training.py
        - src/realgap/droid/env.py
        - src/realgap/rl
        - src/realgap/sim
        - src/realgap/effects
        - src/realgap/spec.py
        - src/realgap/tasks
      params:
        - droid.seed
        - droid.model
        - droid.heldout.model
        - droid.policy.env
        - droid.policy.ppo
        - droid.policy.knob_offset_noise
        - droid.measure.noise.q
        - droid.measure.noise.dq
        - droid.measure.noise.tau
        - droid.heldout.policy.seeds
        - droid.heldout.policy.total_timesteps
        - droid.heldout.policy.gate
      outs:
        - models/droid_heldout_policies/DR
  droid-heldout-transfer:
    foreach: ${droid.heldout.realities}
    do:
      cmd: python stages/droid_heldout.py transfer ${item}
      deps:
        - stages/droid_heldout.py
        - src/realgap/droid/heldout.py
        - src/realgap/droid/intervals.py
        - src/realgap/droid/policy.py
        - src/realgap/droid/training.py
        - src/realgap/rl
        - src/realgap/sim
        - src/realgap/effects
        - src/realgap/spec.py
        - src/realgap/tasks
        - src/realgap/gap/reality.py
        - models/droid_heldout/${item}
        - models/droid_heldout_policies/${item}
        - models/droid_heldout_policies/DR
      params:
        - droid.seed
        - droid.policy.env
        - droid.policy.knob_offset_noise
        - droid.measure.noise.q
        - droid.measure.noise.dq
        - droid.measure.noise.tau
        - droid.heldout.dev_seeds
        - droid.heldout.eval_seeds
        - droid.heldout.dev_variants
        - droid.heldout.policy
        - droid.heldout.bootstrap
      metrics:
        - reports/droid_heldout/${item}/transfer.json:
            cache: true
  droid-heldout-table:
    foreach: ${droid.heldout.run}
    do:
      cmd: python stages/droid_heldout.py table ${item}
      deps:
        - stages/droid_heldout.py
        - src/realgap/droid/heldout.py
        - src/realgap/droid/intervals.py
        - reports/droid_heldout
      params:
        - droid.seed
        - droid.heldout.realities
        - droid.heldout.policy
        - droid.heldout.bootstrap
      outs:
        - reports/droid_heldout_table.md
      metrics:
        - reports/droid_heldout.json:
            cache: true

  # ---- sewing (thesis ch. 3) -------------------------------------------------------------
  sewing-collect:
    cmd: python stages/sewing_collect.py
    deps:
      - stages/sewing_collect.py
      - src/realgap/sewing/demos.py
      - src/realgap/sewing/pipeline.py
      - src/realgap/tasks/sewing.py
      - src/realgap/measurements
    params:
      - sewing.seed
      - sewing.demos
    outs:
      - data/sewing/demos
  sewing-smooth:
    cmd: python stages/sewing_smooth.py
    deps:
      - stages/sewing_smooth.py
      - src/realgap/sewing/trajectory.py
      - src/realgap/sewing/kinematics.py
      - src/realgap/sewing/evaluate.py
      - src/realgap/sewing/pipeline.py
      - data/sewing/demos
    params:
      - sewing.smooth
    outs:
      - data/sewing/smoothed
  sewing-align:
    cmd: python stages/sewing_align.py
    deps:
      - stages/sewing_align.py
      - src/realgap/sewing/trajectory.py
      - src/realgap/sewing/figures.py
      - src/realgap/sewing/pipeline.py
      - data/sewing/smoothed
    params:
      - sewing.seed
      - sewing.align
    outs:
      - data/sewing/align
      - reports/sewing/figures/fig3_4_aligned.png
  sewing-space:
    cmd: python stages/sewing_space.py
    deps:
      - stages/sewing_space.py
      - src/realgap/sewing/space.py
      - src/realgap/sewing/lattice.py
      - src/realgap/sewing/kinematics.py
      - src/realgap/sewing/pipeline.py
      - data/sewing/smoothed
      - data/sewing/align
    params:
      - sewing.space
      - sewing.workers
    outs:
      - data/sewing/space
  sewing-train:
    cmd: python stages/sewing_train.py
    deps:
      - stages/sewing_train.py
      - src/realgap/sewing/env.py
      - src/realgap/sewing/reward.py
      - src/realgap/sewing/learn.py
      - src/realgap/sewing/pipeline.py
      - src/realgap/rl/algorithms.py
      - src/realgap/rl/envs.py
      - data/sewing/space
    params:
      - sewing.seed
      - sewing.workers
      - sewing.reward
      - sewing.dqn
    outs:
      - models/sewing
      - reports/sewing/learning_curves.csv:
          cache: true
    metrics:
      - reports/sewing/train.json:
          cache: true
  sewing-evaluate:
    cmd: python stages/sewing_evaluate.py
    deps:
      - stages/sewing_evaluate.py
      - src/realgap/sewing/evaluate.py
      - src/realgap/sewing/report.py
      - src/realgap/sewing/execute.py
      - src/realgap/sewing/figures.py
      - src/realgap/sewing/kinematics.py
      - src/realgap/sewing/trajectory.py
      - src/realgap/sewing/space.py
      - data/sewing/smoothed
      - data/sewing/align
      - data/sewing/space
      - models/sewing
    params:
      - sewing.reward.weights
      - sewing.smooth.window
    outs:
      - reports/sewing/figures/fig3_6_optimised_vs_best.png
      - reports/sewing/figures/fig3_7_lengths.png
      - reports/sewing/lengths.csv:
          cache: true
      - reports/sewing/trials.csv:
          cache: true
      - reports/sewing/executed.npz
    metrics:
      - reports/sewing/metrics.json:
          cache: true
  # Tab. 3.2: one stage per weight setting (sewing.sensitivity.settings), then the table.
  sewing-sensitivity:
    foreach: ${sewing.sensitivity.settings}
    do:
      cmd: python stages/sewing_sensitivity.py ${key}
      deps:
        - stages/sewing_sensitivity.py
        - src/realgap/sewing/env.py
        - src/realgap/sewing/reward.py
        - src/realgap/sewing/learn.py
        - src/realgap/sewing/pipeline.py
        - src/realgap/sewing/report.py
        - src/realgap/rl/algorithms.py
        - data/sewing/space
      params:
        - sewing.seed
        - sewing.workers
        - sewing.reward.bias
        - sewing.reward.collision_penalty
        - sewing.reward.max_steps
        - sewing.reward.length_ref
        - sewing.dqn
        - sewing.sensitivity.learner
        - sewing.sensitivity.trials
        - sewing.sensitivity.episodes
        - sewing.sensitivity.settings.${key}
      outs:
        - reports/sewing/sensitivity/${key}.json:
            cache: true
  sewing-table:
    cmd: python stages/sewing_table.py
    deps:
      - stages/sewing_table.py
      - src/realgap/sewing/report.py
      - src/realgap/sewing/figures.py
      - reports/sewing/sensitivity/w1_10.json
      - reports/sewing/sensitivity/w1_4.json
      - reports/sewing/sensitivity/w1_2.json
      - reports/sewing/sensitivity/w111.json
      - reports/sewing/sensitivity/w1_0p5.json
      - reports/sewing/sensitivity/w1_0.json
      - reports/sewing/sensitivity/w2_10.json
      - reports/sewing/sensitivity/w2_4.json
      - reports/sewing/sensitivity/w2_2.json
      - reports/sewing/sensitivity/w2_0p5.json
      - reports/sewing/sensitivity/w2_0.json
      - reports/sewing/sensitivity/w3_10.json
      - reports/sewing/sensitivity/w3_4.json
      - reports/sewing/sensitivity/w3_2.json
      - reports/sewing/sensitivity/w3_0p5.json
      - reports/sewing/sensitivity/w3_0.json
    params:
      - sewing.sensitivity
    outs:
      - reports/sewing/table_3_2.md
      - reports/sewing/figures/tab3_2_pareto.png
    metrics:
      - reports/sewing/sensitivity.json:
          cache: true
  # ---- tactile (thesis ch. 6) ------------------------------------------------------------
  tactile-probe:
    cmd: python stages/tactile_probe.py
    deps:
      - stages/tactile_probe.py
      - src/realgap/tactile/reality.py
      - src/realgap/tactile/sensor.py
      - src/realgap/tactile/files.py
      - src/realgap/tactile/pipeline.py
    params:
      - tactile.reality
      - tactile.probe
    outs:
      - data/tactile/probe
  tactile-calibrate:
    cmd: python stages/tactile_calibrate.py
    deps:
      - stages/tactile_calibrate.py
      - src/realgap/tactile/calibration.py
      - src/realgap/tactile/files.py
      - src/realgap/tactile/pipeline.py
      - data/tactile/probe/probes.csv
    outs:
      - data/tactile/calibration
  tactile-indent:
    cmd: python stages/tactile_indent.py
    deps:
      - stages/tactile_indent.py
      - src/realgap/tactile/reality.py
      - src/realgap/tactile/sensor.py
      - src/realgap/tactile/indentation.py
      - src/realgap/tactile/files.py
      - src/realgap/tactile/pipeline.py
      - src/realgap/tasks/taxel.py
      - data/tactile/calibration
    params:
      - tactile.workers
      - tactile.profile
      - tactile.reality
      - tactile.indent
    outs:
      - data/tactile/indent
  tactile-identify:
    cmd: python stages/tactile_identify.py
    deps:
      - stages/tactile_identify.py
      - src/realgap/tactile/identify.py
      - src/realgap/tactile/sensor.py
      - src/realgap/tactile/indentation.py
      - src/realgap/tactile/evaluate.py
      - src/realgap/tactile/pipeline.py
      - data/tactile/calibration
      - data/tactile/indent
    params:
      - tactile.workers
      - tactile.profile
      - tactile.prior
      - tactile.identify
      - tactile.evaluate.baseline_samples
    outs:
      - models/tactile
  tactile-encode:
    cmd: python stages/tactile_encode.py
    deps:
      - stages/tactile_encode.py
      - src/realgap/tactile/encoders.py
      - src/realgap/tactile/figures.py
      - src/realgap/tactile/evaluate.py
      - src/realgap/tactile/sensor.py
      - src/realgap/tactile/indentation.py
      - src/realgap/tactile/pipeline.py
      - data/tactile/calibration
      - data/tactile/indent
      - models/tactile/omega.npz
    params:
      - tactile.workers
      - tactile.profile
      - tactile.prior
      - tactile.evaluate.baseline_samples
      - tactile.encode
    outs:
      - models/tactile_encoders
      - reports/tactile/fig6_4_latents.png
    metrics:
      - reports/tactile/latent.json:
          cache: false
  tactile-evaluate:
    cmd: python stages/tactile_evaluate.py
    deps:
      - stages/tactile_evaluate.py
      - src/realgap/tactile/evaluate.py
      - src/realgap/tactile/figures.py
      - src/realgap/tactile/figures_grasp.py
      - src/realgap/tactile/sensor.py
      - src/realgap/tactile/indentation.py
      - src/realgap/tactile/pipeline.py
      - src/realgap/tactile/student.py
      - src/realgap/tactile/student_env.py
      - src/realgap/tactile/student_skin.py
      - src/realgap/tactile/student_stage.py
      - src/realgap/tactile/grasp.py
      - src/realgap/tactile/grasp_scene.py
      - src/realgap/tactile/grasp_cost.py
      - src/realgap/rl/ensemble.py
      - data/tactile/probe
      - data/tactile/calibration
      - data/tactile/indent
      - models/tactile/omega.npz
      - models/tactile_encoders/encoders.pt
      - models/tactile_student
      - reports/tactile/latent.json
    params:
      - tactile.workers
      - tactile.profile
      - tactile.prior
      - tactile.evaluate
      - tactile.student
    outs:
      - reports/tactile/fig6_3_responses.png
      - reports/tactile/fig6_6_success.png
      - reports/tactile/fig6_7_gap.png
      - reports/tactile/gap.json
    metrics:
      - reports/tactile/metrics.json:
          cache: false
  tactile-expert:
    cmd: python stages/tactile_expert.py
    deps:
      - stages/tactile_expert.py
      - src/realgap/tactile/grasp_stage.py
      - src/realgap/tactile/grasp.py
      - src/realgap/tactile/grasp_scene.py
      - src/realgap/tactile/grasp_cost.py
      - src/realgap/tactile/sensor.py
      - src/realgap/rl/mppi.py
      - models/tactile/omega.npz
    params:
      - tactile.workers
      - tactile.expert
    outs:
      - data/tactile/expert
    metrics:
      - reports/tactile/expert.json:
          cache: false
  tactile-train:
    cmd: python stages/tactile_train.py
    deps:
      - stages/tactile_train.py
      - src/realgap/tactile/student.py
      - src/realgap/tactile/student_env.py
      - src/realgap/tactile/student_skin.py
      - src/realgap/tactile/student_stage.py
      - src/realgap/tactile/grasp.py
      - src/realgap/tactile/grasp_scene.py
      - src/realgap/tactile/grasp_cost.py
      - src/realgap/tactile/sensor.py
      - src/realgap/tactile/reality.py
      - src/realgap/tactile/student_dagger.py
      - src/realgap/tactile/grasp_stage.py
      - src/realgap/rl/algorithms.py
      - src/realgap/rl/seeding.py
      - src/realgap/rl/mppi.py
      - src/realgap/rl/ensemble.py
      - data/tactile/calibration
      - data/tactile/indent
      - models/tactile/omega.npz
      - models/tactile_encoders/encoders.pt
      - data/tactile/expert/transitions.npz
    params:
      - tactile.workers
      - tactile.profile
      - tactile.prior
      - tactile.reality
      - tactile.evaluate.baseline_samples
      - tactile.student
      - tactile.expert.mppi
      - tactile.expert.planning
      - tactile.expert.taxel_scale
    outs:
      - models/tactile_student
    metrics:
      - reports/tactile/train.json:
          cache: false

  # ---- bottleneck (thesis ch. 4) ---------------------------------------------------------
  bottleneck-demo:
    cmd: python stages/bottleneck_demo.py
    deps:
      - stages/bottleneck_demo.py
      - src/realgap/bottleneck/pipeline.py
      - src/realgap/bottleneck/episodes.py
      - src/realgap/bottleneck/sim.py
      - src/realgap/bottleneck/data.py
      - src/realgap/sim/scenes/bottleneck_peg.xml
      - src/realgap/sim/scenes/bottleneck_door.xml
    params:
      - bottleneck.seed
      - bottleneck.nthread
      - bottleneck.motion
      - bottleneck.demo_every
      - bottleneck.tasks
    outs:
      - data/bottleneck/demo
  bottleneck-explore:
    cmd: python stages/bottleneck_explore.py
    deps:
      - stages/bottleneck_explore.py
      - src/realgap/bottleneck/pipeline.py
      - src/realgap/bottleneck/episodes.py
      - src/realgap/bottleneck/sim.py
      - src/realgap/bottleneck/data.py
      - src/realgap/sim/scenes/bottleneck_peg.xml
      - src/realgap/sim/scenes/bottleneck_door.xml
    params:
      - bottleneck.seed
      - bottleneck.nthread
      - bottleneck.motion
      - bottleneck.tasks
      - bottleneck.explore
    outs:
      - data/bottleneck/explore
  bottleneck-train:
    cmd: python stages/bottleneck_train.py
    deps:
      - stages/bottleneck_train.py
      - src/realgap/bottleneck/pipeline.py
      - src/realgap/bottleneck/estimators.py
      - src/realgap/bottleneck/data.py
      - data/bottleneck/explore
    params:
      - bottleneck.seed
      - bottleneck.tasks
      - bottleneck.train
    outs:
      - models/bottleneck/estimators
    metrics:
      - reports/bottleneck/train.json:
          cache: false
  bottleneck-ppo:
    cmd: python stages/bottleneck_ppo.py
    deps:
      - stages/bottleneck_ppo.py
      - src/realgap/bottleneck/pipeline.py
      - src/realgap/bottleneck/env.py
      - src/realgap/bottleneck/episodes.py
      - src/realgap/bottleneck/sim.py
      - src/realgap/sim/scenes/bottleneck_peg.xml
      - src/realgap/sim/scenes/bottleneck_door.xml
    params:
      - bottleneck.seed
      - bottleneck.motion
      - bottleneck.tasks
      - bottleneck.ppo
    outs:
      - models/bottleneck/ppo
    metrics:
      - reports/bottleneck/ppo.json:
          cache: false
  bottleneck-execute:
    cmd: python stages/bottleneck_execute.py
    deps:
      - stages/bottleneck_execute.py
      - src/realgap/bottleneck/pipeline.py
      - src/realgap/bottleneck/episodes.py
      - src/realgap/bottleneck/estimators.py
      - src/realgap/bottleneck/probing.py
      - src/realgap/bottleneck/env.py
      - src/realgap/bottleneck/sim.py
      - src/realgap/sim/scenes/bottleneck_peg.xml
      - src/realgap/sim/scenes/bottleneck_door.xml
      - data/bottleneck/demo
      - data/bottleneck/explore
      - models/bottleneck/estimators
      - models/bottleneck/ppo
    params:
      - bottleneck.seed
      - bottleneck.nthread
      - bottleneck.motion
      - bottleneck.tasks
      - bottleneck.ppo.episode_steps
      - bottleneck.execute
    outs:
      - data/bottleneck/execute
  bottleneck-evaluate:
    cmd: python stages/bottleneck_evaluate.py
    deps:
      - stages/bottleneck_evaluate.py
      - src/realgap/bottleneck/report.py
      - data/bottleneck/execute
    params:
      - bottleneck.evaluate
    outs:
      - reports/bottleneck/figures
      - reports/bottleneck/table4_1.md:
          cache: false
      - reports/bottleneck/estimate_vs_steps.csv:
          cache: false
    metrics:
      - reports/bottleneck/metrics.json:
          cache: false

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
  - reports/sewing/learning_curves.csv:
      x: timesteps
      y: return_mean
      title: "sewing: DQN learning curves (return per episode, all trials)"
  - reports/sewing/lengths.csv:
      x: trajectory
      y: [ctraj, qtraj]
      template: bar_horizontal
      title: "Fig. 3.7: trajectory lengths (Cartesian m, joint rad)"
  - reports/sewing/figures/fig3_4_aligned.png
  - reports/sewing/figures/fig3_6_optimised_vs_best.png
  - reports/sewing/figures/fig3_7_lengths.png
  - reports/sewing/figures/tab3_2_pareto.png
  - reports/tactile/fig6_3_responses.png
  - reports/tactile/fig6_4_latents.png
  - reports/tactile/fig6_6_success.png
  - reports/tactile/fig6_7_gap.png
  - reports/bottleneck/estimate_vs_steps.csv:
      x: step
      y: [error_mm, std_mm]
      title: "Fig. 4.4: HD+GP aggregate error and its std against exploration steps (peg, mean over episodes)"
  - reports/bottleneck/figures/fig4_3_paths.png
  - reports/bottleneck/figures/fig4_4_estimate.png
  - reports/bottleneck/figures/calibration.png
