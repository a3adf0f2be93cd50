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
  space:
    voxel: 0.002          # [m]
    sigma_floor: 0.002    # [m]: the tube is at least one voxel wide where the demonstrations agree
    ik_iters: 10
    ik_tol: 1.0e-4
  reward:                 # Eq. 3.1
    weights: [1, 10, 1]   # w1 (joint change), w2 (length), w3 (turning angle): the thesis's choice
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
    n_envs: 8              # 8 episodes side by side, one gradient step per 8 transitions (speed; same greedy length on the development tube)
    train_freq: 1
    gradient_steps: 1
    tau: 1.0
    target_update_interval: 500
    net_arch: [400, 200]
  sensitivity:            # Tab. 3.2
    trials: 2              # full profile: 10
    episodes: 100          # full profile: 200 (Tab. 3.1)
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
