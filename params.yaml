# realgap pipeline parameters: one section per stage; dvc.yaml makes each stage depend on its section.
# Profile: default (2 cores). Paper-scale: see README "Profiles".

# Where batches of independent work run (realgap.exec): populations, trainings, datasets. Results
# are bit-identical on every back end, so no stage declares this and changing it re-runs nothing.
executor:
  kind: local                # or ray, with address: auto | HOST:PORT | local, threads_per_task: 1

droid:
  seed: 0
  demo:
    start_pose: a            # Fig. 5.3 (a); the validation demo uses b
    validation_pose: b
    open_angle_deg: 40.0
    rate: 1000.0             # Hz
  measure:
    n_trials: 10             # N real trajectories (thesis: 10)
    variants: [door, door_1spring, door_2spring]   # Fig. 5.2d: 0, 1, 2 hinge springs
    noise: {tau: 0.05, q: 0.0001, dq: 0.002, door_angle: 0.005}
    trial_jitter: 0.0
  identify:
    popsize: 30              # Algorithm 3: M
    elite: 5                 # x best
    max_iter: 40
    sigma0: 1.0
    min_iter: 5
    warm_start: true
    warm_starts: [0.0, 2.0]  # least-squares starts: stick-slip parameters at mu_init + k sigma_init
    ls_tol: 0.0              # every least-squares iteration of every start (the default 1e-3 stops at the floor): keeps Phi* as published
    floor_factor: 1.1
    penalty: 10.0            # c of Eq. 5.1
    nthread: 2
  # Phase 3 (Tab. 5.2, Fig. 5.6, §5.3.4): PPO policies trained on Phi_init, mu_opt and Phi*.
  policy:
    workers: 2               # trainings in parallel (one process and one torch thread each)
    seeds: 3                 # trainings per method (same seeds for every method); runs are spread over them
    eval_runs: 30            # per method, in sim and in reality
    reality: door            # the reality variant the policies are tested on
    knob_shifts: [-0.05, -0.10, -0.15]   # m along the door's lever arm (§5.3.4), one Phi* policy each
    knob_offset_noise: 0.002 # m, camera noise on the gripper-knob offset (other groups: measure.noise)
    unidentified_widen: 3.0  # DROID_DR: sigma_init x this for parameters the torques do not identify
    env: {substeps: 20, max_steps: 150, action_scale: 0.02, start_noise: 0.005}
    ppo:
      total_timesteps: 200000
      n_envs: 4
      n_steps: 256
      batch_size: 64
      n_epochs: 10
      learning_rate: 0.001   # thesis: Adam, step size 1e-3; actor and critic 2x64 tanh
  # Model spec identified by the droid pipeline: the plain door model plus the rest of Tab. 5.1.
  # Free elements carry mean/std (Phi_init = Tab. 5.1 mu_init, Sigma_init as standard deviations).
  model:
    task: door
    effects:
      door_mass: {mass: {mean: 1.144, std: 0.5}}
      knob_mass: {mass: {mean: 0.199, std: 0.1}}
      hinge_damping: {damping: {mean: 2.0, std: 1.0}}
      joint_damping:
        damping: {mean: [100, 100, 100, 100, 100, 10, 0.4], std: [2, 2, 2, 2, 2, 1, 0.2]}
      hinge_spring:
        stiffness: {mean: 0.01, std: 0.005}
        rest_angle: {value: 0.0}
      hinge_friction: {frictionloss: {mean: 0.05, std: 0.025}}
      finger_friction:
        sliding: {mean: [0.5, 0.5], std: [0.25, 0.25]}
        torsional: {mean: [0.5, 0.5], std: [0.25, 0.25]}
  # Tab. 5.2 on held-out realities (realgap.droid.heldout, README "Held-out realities"). Opt-in:
  # with `realities` and `run` empty DVC builds none of its stages, so `make run` keeps its budget.
  # Default profile: realities [door_2spring, sample5, sample6] and run [heldout];
  # full profile: [door_2spring, sample5, sample6, sample7, sample8].
  heldout:
    realities: []
    run: []                   # [heldout]: DR's policies (once for every reality) and the table
    dev_seeds: [1, 2, 3, 4, 9, 10, 11, 12]   # looked at while building this (benchmarks/design.py, the rest-angle probe; 9-12 the transfer probe)
    eval_seeds: [5, 6, 7, 8]  # evaluation only: no setting was chosen on them
    dev_variants: [door, door_1spring]  # door variants settings were chosen on (door_2spring: evaluation)
    model: {}                 # laid over droid.model; a free rest angle was tried on door_1spring and not kept (README)
    identify: {}              # overrides of droid.identify
    policy:
      seeds: 6                # 6 x 100 k: the PPO steps of 3 x 200 k, twice the policies (README "Six seeds of 100 k steps")
      eval_runs: 60           # per cell, run k by training seed k mod seeds
      total_timesteps: 100000
      # training check in simulation only (realgap.droid.policy.Gate): a policy opening < 90 % of 30
      # doors drawn uniformly over its distribution's mean +- 2 sigma (box) is retrained with seed +
      # 100 k, k <= 2; chosen on development realities 3, 9, 10 (README "A stress check")
      gate: {runs: 30, success: 0.9, retries: 2, box: 2.0}
    bootstrap: 2000           # replicates of the seeds-and-runs bootstrap

# Sewing pipeline (thesis ch. 3). Default profile sized for `dvc repro --glob 'sewing-*'` in
# <= 15 min on 2 cores; full profile (README): sensitivity.trials 10, sensitivity.episodes 200.
sewing:
  seed: 1                 # the evaluated data set (DQN settings were chosen on seed 0's demonstrations)
  workers: 2              # trainings / lattices in parallel, each its own seeded process
  demos:                  # the novice generator (realgap.sewing.demos.NoviceConfig)
    n_demos: 13
    n_novices: 5
    rate: 20.0
    min_steps: 87
    max_steps: 163
    detour: [0.010, 0.035]
    jerks: [1, 4]
    jerk_size: 0.012
    pauses: [0, 3]
    pause_steps: [4, 12]
    wander: 0.004
    start_spread: 0.004
    speed_unevenness: 0.5
    marker_noise: 0.0003
    rot_noise: 0.005
    mandrel_offset: 0.03
    mandrel_tilt: 0.08
    mandrel_drift: 0.002
  smooth:
    window: 10            # moving average (thesis)
    held_out: 3           # the best demonstrations, kept for testing
  align:
    n_trials: 10
    per_trial: 5          # demonstrations per trial, drawn from the 10 training ones
    sakoe_chiba_radius: null   # an integer: DTW within that band
    dba_iter: 30
    warp_window: 10       # moving average of each DTW warp: the demonstrations' own window (smooth.window)
  space:
    voxel: 0.002          # [m]
    sigma_floor: 0.002    # [m]: the tube is at least one voxel wide where the demonstrations agree
    ik_iters: 10
    ik_tol: 1.0e-4
  reward:                 # Eq. 3.1
    weights: [1, 10, 1]   # w1 (joint change), w2 (length), w3 (turning angle): the thesis's choice
    length_ref: tube      # ℓ of the length term: μ̄'s mean step ("step": per step, the literal reading; see README)
    bias: 10
    collision_penalty: 20
    max_steps: 284        # Tab. 3.1
  dqn:                    # Tab. 3.1 where it says; SB3 DQN through realgap.rl
    episodes: 200
    learning_rate: 0.002  # Tab. 3.1's "step size"
    gamma: 0.99
    batch_size: 32
    buffer_size: 50000
    learning_starts: 500
    n_envs: 8              # 8 episodes side by side (batched forward passes); updates per transition: gradient_steps
    train_freq: 1
    gradient_steps: -1     # one mini-batch per transition (Tab. 3.1: an update at every step), whatever n_envs
    tau: 1.0
    target_update_interval: 500
    exploration_initial_eps: 0.75   # Tab. 3.1: ε = 0.75·(N − e)/N, linear to 0 over the whole budget
    exploration_final_eps: 0.0
    exploration_fraction: 1.0
    net_arch: [400, 200]
    mean_episodes: 1       # μ̄'s episode put into the replay buffer before learning (per environment; README)
    double_q: true         # double-DQN target (chosen on development data: README)
  sensitivity:            # Tab. 3.2
    learner: exact         # "exact": each setting's best-return path (no learning); full profile: dqn
    trials: 1              # full profile: 10 (the thesis's)
    episodes: 200          # DQN only (Tab. 3.1)
    settings:
      w1_10: [10, 1, 1]
      w1_4: [4, 1, 1]
      w1_2: [2, 1, 1]
      w111: [1, 1, 1]
      w1_0p5: [0.5, 1, 1]
      w1_0: [0, 1, 1]
      w2_10: [1, 10, 1]
      w2_4: [1, 4, 1]
      w2_2: [1, 2, 1]
      w2_0p5: [1, 0.5, 1]
      w2_0: [1, 0, 1]
      w3_10: [1, 1, 10]
      w3_4: [1, 1, 4]
      w3_2: [1, 1, 2]
      w3_0p5: [1, 1, 0.5]
      w3_0: [1, 1, 0]

# ---- tactile (thesis ch. 6) -----------------------------------------------------------------
tactile:
  workers: 2                   # threads of each batched rollout (the results do not depend on it)
  profile:                     # one indentation: 20 ms above the pad, in at grasp speed, hold, out
    duration: 0.2              # s
    start: 0.02                # s
    lift: 3.0e-4               # m above the surface at the start
    speed: 0.02                # m/s (grasp-like)
    hold: 0.04                 # s
    rate: 200                  # Hz, the skin's acquisition rate
  reality:                     # the hidden skin of the stand-in
    seed: 3
    mean: {mass: 1.5e-3, stiffness: 200.0, damping: 0.35, gap: 2.2e-4, tc: 2.2e-3}   # sheet mean (not mu_init)
    spread: {mass: 0.15, stiffness: 0.2, damping: 0.2, gap: 0.25, tc: 0.15}         # per-taxel log-normal std
    readout: {gain: 1000.0, gain_spread: 0.2, baseline: 50.0, saturation: 0.15, noise: 0.5}  # counts/N, log std, counts, N, counts
    misalignment: {shift: [4.0e-4, -3.0e-4], rotation: 0.03, stretch: 0.02}           # m, rad, relative
  probe:                       # kinematic calibration touches (thesis: rows 1, 5, 9, 12)
    rows: [1, 5, 9, 12]
    repeats: 5
    noise: 5.0e-5              # m per axis, the arm as a measuring tool
    seed: 1
  indent:
    depth: 1.0e-3              # m, thesis: 1 mm +- 0.1 mm
    depth_tol: 1.0e-4
    per_taxel: 3               # small-sphere indentations of every taxel (identification set)
    encoder: {indenters: [small_sphere, large_sphere, flat_head, cross], per_indenter: 25}  # paired, trains the real encoder (12 before session 24: README)
    heldout: {indenters: [large_sphere, flat_head, cross], per_indenter: 12}                 # evaluation only
    seed: 2
  prior:                       # Omega_init: log-normal around mu_init (hand-set, like the thesis's)
    mean: {mass: 2.0e-3, stiffness: 150.0, damping: 0.5, gap: 3.0e-4, tc: 3.0e-3, saturation: 0.5}
    log_std: {mass: 0.5, stiffness: 0.5, damping: 0.5, gap: 0.5, tc: 0.5, saturation: 1.0}
    lower: {mass: 2.0e-4, stiffness: 10.0, damping: 0.02, gap: 3.0e-5, tc: 5.25e-4, saturation: 0.01}  # tc: MuJoCo's 2 timesteps
    upper: {mass: 2.0e-2, stiffness: 2000.0, damping: 5.0, gap: 1.5e-3, tc: 0.02, saturation: 20.0}
  identify:                    # per-taxel CMA-ES, all taxels x population in one rollout per generation
    popsize: 10
    elite: 5
    generations: 15
    sigma0: 1.0
    w1: 1.0
    w2: 1.0
    seed: 0
    refine: 5                  # Levenberg-Marquardt steps from the CMA-ES mean; Omega*'s covariance: Laplace there
    hierarchical: 0            # EM rounds of the sheet prior (README: built, measured, off: held-out NRMSE unchanged, 2-sigma coverage fell)
  evaluate:
    baseline_samples: 3        # samples before contact that give each trial's baseline
    active: 0.05               # NRMSE counts a trial's channels whose normalised peak exceeds this
    grasp:                     # Tab. 6.1, Fig. 6.6/6.7: the students on the unseen test objects (README)
      objects: [box_flat, box_tall, cylinder_thin, cylinder_wide, sphere_small, capsule_long]
      sim_trials: 3            # per object; paper profile 50 (thesis)
      real_trials: 3           # per object on the stand-in's skin; paper profile 20 (thesis)
      seed: 100000             # evaluation seeds: apart from every training episode's
  encode:                      # sim autoencoder 72 -> 16 -> 72 and the real encoder (thesis 6.2.3)
    latent: 16
    hidden: [128, 64]
    batch: 128
    epochs: 40
    lr: 1.0e-3
    sheets: 4                  # sheets drawn from Omega* that generate the autoencoder's frames
    threshold: 0.05            # a frame is used when some taxel exceeds this share of its scale
    align: 10.0                # joint phase: weight of the pairs' latent error (0: the thesis's two steps);
    align_epochs: 40           #   both chosen on a fresh development stream (benchmarks/tactile_latent_align.py)
    seed: 0
  expert:                      # MPPI expert on task grasp (thesis 6.2.4); M, N, lambda, filter: not in the thesis,
    objects: [box_small, cylinder_mid, sphere_mid, capsule_mid]   # chosen on these training objects only (README)
    episodes: 16               # per object (was 1 when the expert planned on the full scene; README)
    seed: 0
    taxel_scale: 0.05          # N: touch force of an "activated" taxel (C_tactile's scaling)
    planning:                  # plan on the rigid-pad model (no taxel slides, 2 ms), act and record in the full scene
      model: rigid
      timestep: 0.002
      execution_noise: 0.05    # DART: executed action = plan + N(0, 0.05 half range); the plan's action recorded
      synergy: none            # finger sampling noise per joint; flexion: along one flexion per finger (README: not kept)
      belief: "true"           # the object where it is; seen: at its vision estimate until first touch (README: not kept)
    mppi:
      samples: 16              # M action sequences per planning step (one batched rollout)
      horizon: 5               # N planning steps (0.2 s look-ahead at control 0.04 s)
      temperature: 0.1         # lambda, as a share of the sample set's cost spread
      noise: 0.15              # sampling std as a share of each action's half range
      smoothing: 0.6           # low-pass AR(1) coefficient of the noise along the horizon
    episode:
      duration: 2.0            # s
      control: 0.04            # s per planning step
      vision_error: 0.02       # m, thesis: "errors of up to 2 cm"
      workspace: 0.03          # m: object position uniform in +- this (x, y)
      open: -0.35              # rad: initial flexion of the fingers' first joint
      lift: 0.05               # success: object centre >= 5 cm up ...
      hold: 1.0                # ... for 1 s
  student:                     # TD3 students of B1-B5 and the proposed method (thesis 6.2.5, 6.3.2; README)
    methods: [B1, B2, B3, B4, B5, proposed]
    objects: [box_small, cylinder_mid, sphere_mid, capsule_mid]   # training objects (the expert's)
    history: 3                 # observation frames
    noise: {hand: 1.0e-3, fingers: 5.0e-3}   # m, rad: std of the proprioception the student sees
    taxel_scale: 0.05          # N: C_tactile's scaling, the expert's
    action_frame: relative     # base and finger targets as offsets from where they are (seen, hand, world: README)
    label_smoothing: 5         # control steps: the expert's targets averaged over a centred window (1: as recorded; README)
    ensemble: 5                # students per method (td3.seed + k), their actions averaged (1: one student; README)
    episode: {duration: 3.0, control: 0.04, vision_error: 0.02, workspace: 0.03, open: -0.35, lift: 0.05, hold: 1.0}
    td3:
      seed: 0
      imitation_epochs: 100    # behaviour cloning of the expert's actions before TD3
      critic_steps: 200        # critic updates on the seeded buffer before TD3
      bc_alpha: 0.1            # TD3+BC: actor loss -0.1 Q/mean|Q| + BC on the expert's (BC-dominated; README)
      hyper: {total_timesteps: 75, learning_starts: 0, batch_size: 128, buffer_size: 20000, learning_rate: 3.0e-4,
              gamma: 0.98, action_noise: 0.1, net_arch: [256, 256]}
    dagger:                    # the expert relabels the imitating student's states before the critic (README)
      rounds: 0                # 0: BC only (development objects: DAgger did not help, README)
      episodes: 4              # student episodes per round, the training objects in turn
      beta: 0.5                # round 0: a step executes the expert's action with this probability ...
      beta_decay: 0.5          # ... round i: beta * beta_decay^i
      refit_epochs: 30         # BC epochs on the aggregate after each round
      seed: 20000              # rollout seeds: apart from the expert's (0+), development (50000+), evaluation (100000+)

bottleneck:               # thesis ch. 4 (realgap.bottleneck); lengths in metres
  seed: 0
  nthread: 2              # threads of each batched mujoco rollout (independent simulations)
  demo_every: 5           # the demonstration is stored every 5 physics steps (100 Hz)
  motion:                 # physics steps (2 ms) per waypoint segment, and of its linear ramp
    segment: 100
    ramp: 50
    press_hold: 1         # each press held one more segment: the observation is the settled contact
  tasks:
    peg:
      object: [0.46, 0.0, 0.30]   # hole centre at the plate's surface, nominal (demo, training)
      bottleneck: [0.0, 0.0, 0.0]  # peg tip on the hole centre, at the surface
      spread: 0.05        # test holes moved within +-5 cm
      vision_error: 0.01  # thesis: the vision start is within 1 cm
      wiggle: 0.01        # thesis: exploration within +-1 cm of the start
      lift: 0.015
      press: 0.015
      clearance: 0.002    # radial: Ø 33 mm hole, Ø 29 mm peg
      wiggle_mode: slide  # the thesis's wiggle: slide in contact (a press only finds the hole within 2 mm)
      slide_depth: 0.004  # ~5 N on the plate while sliding (README: how it was chosen)
      touch_retry: 0.01   # a guarded touch that fell into the hole is redone 1 cm off, on the plate (README: the touch in the hole)
      demo: {waypoints: [[0.0, 0.0, 0.03, 0.0]], hold: 4}   # 3 cm down along the tool axis
      success: {sensor: tcp_in_object, index: 2, sign: -1, threshold: 0.015}   # 15 mm deep
      reality: {friction_scale: 1.4, geom_size: {peg: 0.0005}, ft_bias: [0.8, -0.5, 1.5, 0.03, -0.02, 0.01],
                ft_gain: 1.03, ft_noise: [0.3, 0.01]}
    door_knob:
      object: [0.46, 0.0, 0.30]   # the knob bar's centre
      bottleneck: [0.0, 0.0, 0.0]
      spread: 0.05
      vision_error: 0.01
      wiggle: 0.01
      lift: 0.03          # clears the bar (12 mm above its centre) from any start
      press: 0.015
      clearance: 0.003    # 30 mm fork on a 24 mm bar
      demo: {waypoints: [[0.0, 0.0, 0.025, 0.0]], arc: {centre: [-0.30, 0.055], angle: 0.873, n: 12, sign: -1},
             hold: 4}     # 25 mm down, then 50 deg along the door's arc about its hinge
      success: {sensor: door_angle, index: 0, sign: 1, threshold: 0.5236}   # open past 30 deg
      angle_sensor: door_angle
      reality: {friction_scale: 1.4, geom_size: {knob_bar: 0.001}, ft_bias: [0.8, -0.5, 1.5, 0.03, -0.02, 0.01],
                ft_gain: 1.03, ft_noise: [0.3, 0.01]}
  explore:
    steps: 1200           # thesis: 1200 steps of self-supervised exploration
    per_episode: 25       # 48 episodes: 48 different bottleneck offsets to learn from (README)
    placed_objects: true  # each episode's object placed at a known random pose within the test spread
  train:
    features:             # observation groups per step the estimators see (README: chosen on development episodes)
      peg: [wrench, force_dir]      # in the hole the offset is the clearance along the wall's normal
      door_knob: [pose, rot, wrench]
    gp: {history: 2, iters: 60, lr: 0.1, subset: 500,
         noise_model: true}  # input-dependent noise from leave-one-out residuals (README)
    mlp: {history: 3, epochs: 2000, weight_decay: 1.0e-4, holdout_episodes: 12,   # hidden and lr: the grid point
          grid: {hidden: [32, 64], lr: [3.0e-3, 1.0e-2]}}        # best on held-out training episodes
  ppo:
    episode_steps: 20
    hyper: {total_timesteps: 1200, n_envs: 1, n_steps: 120, batch_size: 60, n_epochs: 10, learning_rate: 1.0e-3}
  execute:
    trials: 10
    repetitions: 10
    steps: 100            # thesis: 100 exploration steps
    adaptive_min_steps: 10
    adaptive_sigmas: 1.0  # stop once the aggregate's sigma is below the clearance (the issue's rule; README)
    aggregate: inverse_variance   # HD+GP's weights (eq_4_4 or inverse_variance; README: chosen on development episodes)
    active: {rule: max_variance, candidates: 8, samples: 16}   # active probing (issue 5c; README: set before any run, not tuned)
    reality: {tests: 10, steps: 50}
  evaluate:
    keys: {peg: peg, door: door_knob}   # metrics.json key -> task
    thesis:               # Tab. 4.1 (simulation): distance [m], success [%], door angle [deg]; real robot [%]
      peg: {HD: [0.042, 1], HD+Rand: [0.044, 9], PPO: [0.056, 0], HD+MLP: [0.0016, 74], HD+GP: [0.0013, 82]}
      door: {HD: [0.021, 73, 36.38], HD+Rand: [0.019, 66, 31.64], PPO: [0.61, 6, 18.85], HD+MLP: [0.017, 84, 34.81],
             HD+GP: [0.011, 88, 39.16]}
      reality: 80
