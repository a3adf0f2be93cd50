# realgap pipeline parameters: one section per stage; dvc.yaml makes each stage depend on its section.
# Profile: default (2 cores). Paper-scale: see README "Profiles".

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
