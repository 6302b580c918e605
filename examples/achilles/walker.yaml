# Settings of achilles_walk and cimpc-experiments (all of them): cimpc's defaults, the paper's
# values (its parameter file, commit 09dd4e3) with the changes of docs/walker.md#changelog
# (marked "cimpc:"), chosen on the experiment runner's tuning draws. paper.yaml next to this file
# restores the paper's values. `--config FILE` reads a file like this one; absent keys keep
# these values, unknown keys are errors. Schema: docs/walker.md.

# The robot these settings are written for: another robot gets them scaled by dynamic
# similarity from its own leg length and mass (docs/walker.md#robots-of-other-sizes); 0: as written.
reference_robot:
  leg_length: 0.55          # [m] thigh + shank (Achilles)
  mass: 22.23614            # [kg] total

simulator:                  # the physics engine (its own contact model, not the MPC's)
  engine: builtin           # builtin or mujoco (--simulator overrides; docs/simulator.md)
  time_step: 0.001          # [s] 1 kHz control (and the built-in's physics step)
  contact_stiffness: 50000  # [N/m] per sphere (built-in)
  contact_damping: 500      # [N s/m] per sphere, implicit (built-in)
  friction_coefficient: 0.82  # Drake's combined 0.7 / 1.0
  max_penetration: 0.05     # [m] deeper stops the run
  contact_iterations: 50    # projected Gauss-Seidel sweeps
  contact_tolerance: 1.0e-10
  joint_damping: true
  torque_limits: true       # URDF efforts: 35 N m legs and shoulder pitch, 9 N m the others
  mujoco:                   # MuJoCo only (docs/simulator.md#mujoco: how these were chosen)
    substeps: 1             # physics steps per control step
    contact_time_constant: 0.005  # [s] solref[0], >= 2 physics steps
    contact_damping_ratio: 1.0    # solref[1]
    impedance_min: 0.95     # solimp d0
    impedance_max: 0.99     # solimp d_width
    impedance_width: 0.001  # [m] solimp width
    elliptic_cone: true     # Coulomb disc, as the built-in
    joint_limits: false     # as the built-in engine and the controller

# Per-joint settings are written by role (docs/walker.md#per-joint-settings): legs by joint
# (hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, and ankle_roll for six-joint legs; the same on
# both sides), arms as one value or
# one per arm joint of the robot's description, `joints: {name: value}` by name over these; a
# list with one value per velocity coordinate is accepted too. The robot itself (its standing
# configuration, legs and arms) is in its description, achilles.yaml.
pd:                         # joint PD at the simulator rate, on the MPC plan (docs/method/hlip.md#low-level-tracking)
  kp:
    legs: {hip_yaw: 800, hip_roll: 800, hip_pitch: 800, knee: 900, ankle_pitch: 150, ankle_roll: 150}
    arms: 100               # shoulder pitch, roll, yaw, elbow
  kd:
    legs: {hip_yaw: 10, hip_roll: 10, hip_pitch: 10, knee: 10, ankle_pitch: 1, ankle_roll: 1}
    arms: 5

mpc:                        # the CI-MPC (IDTO; paper Tables I, III; docs/method/hlip.md#mpc-set-up)
  num_steps: 25             # N
  time_step: 0.02           # [s] dt (cimpc: paper 0.05; 0.5 s horizon, finer contact timing)
  iterations: 3             # Gauss-Newton iterations per solve
  replan_period: 0.02       # [s] of simulated time: 50 Hz
  coarse_stride: 1          # knots spaced unevenly: the last N - fine_steps intervals are this
  fine_steps: 0             # many time_steps long; 1 keeps them even (docs/walker.md#uneven-knots)
  cost_decay_time: 0.0      # [s] running cost of knot k times exp(-t_k / this); 0: not discounted
  # Weights on the base rotation vector (the paper's 4.0 on the four quaternion entries acts
  # on it as 4 / 4 = 1.0), base position, joints. Arms: shoulder pitch, roll, yaw, elbow.
  # cimpc (paper): base rotation 2.5 (1.0) and angular velocity 1.0 (0.4); hip yaw 0.2 (0.4);
  # ankle 0.3 (0.8), 0.05 (0.08), R 0.003 (0.0005).
  Qq:
    base_rotation: 2.5
    base_position: 1.0
    legs: {hip_yaw: 0.2, hip_roll: 0.4, hip_pitch: 0.4, knee: 0.3, ankle_pitch: 0.3, ankle_roll: 0.3}
    arms: [0.1, 0.1, 0.01, 0.01]
  Qv:
    base_rotation: 1.0
    base_position: [0.1, 0.1, 0.1]  # x, y, z
    legs: {hip_yaw: 0.03, hip_roll: 0.03, hip_pitch: 0.03, knee: 0.03, ankle_pitch: 0.05, ankle_roll: 0.05}
    arms: [0.01, 0.01, 0.001, 0.003]
  R:
    base_rotation: 100
    base_position: 100
    legs: {hip_yaw: 0.001, hip_roll: 0.001, hip_pitch: 0.001, knee: 0.001, ankle_pitch: 0.003, ankle_roll: 0.003}
    arms: 0.005
  Qf_q_scaling: 10.0        # terminal weights = scaling x running weights
  Qf_v_scaling: 10.0
  solver:                   # idto::SolverParameters (docs/trajopt.md lists every key)
    trust_region_initial: 10.0   # Delta0
    trust_region_max: 100000     # Delta_max
    scaling: true
    equality_constraints: false  # base forces are only penalized (R = 100)
    contact:                     # the MPC's smooth compliant contact (docs/method/hlip.md#contact-model-inside-the-mpc)
      stiffness: 2000            # [N/m]
      smoothing: 0.011           # [m] (paper: 0.008; docs/walker.md#changelog)
      dissipation_velocity: 0.1  # [m/s]
      friction_coefficient: 0.5
      stiction_velocity: 0.5     # [m/s]
  foothold_patches:         # the ground under a resting foot the MPC's model lacks (docs/walker.md#foothold-patches)
    enabled: false
    min_height: 0.005       # [m] every sphere of the foot above the known ground by more than this
    max_height: 0.1         # [m] its lowest sphere at most this high
    max_speed: 0.3          # [m/s] every sphere slower than this
    half_size: 0.03         # [m] half side of the patch under each sphere

hlip:                       # reduced-order model and reference generator (HLIP block)
  t_ssp: 0.35               # [s] single-support duration (T_DSP = 0)
  # (the gait clock's lagged phase is a convention: see conventions below)
  gravity: 9.81
  z_apex: 0.06              # [m] swing apex height (cimpc: paper 0.08)
  z_foot_offset: 0.0        # [m]
  bezier_order: 7           # 5 or 7
  hip_bias: 0.3             # [m] foot-to-foot lateral distance
  ux_max: 0.6               # [m] step length limits
  uy_max: 0.4
  vx_max: 0.7               # [m/s] command limits
  vy_max: 0.3
  wz_max_deg: 35            # [deg/s]
  z_com_lower: 0.45         # [m]
  z_com_upper: 0.62
  vx_base_threshold: 0.5    # blend: measured-velocity thresholds
  vy_base_threshold: 0.4
  wz_base_threshold_deg: 20
  blend_rho1: 10.0          # alpha(phi) = 0.5 tanh(rho1 (phi - rho2)) + 0.5 (cimpc: paper 5.0)
  blend_rho2: 0.3           # (cimpc: paper 0.5)

conventions:                # the paper's code vs its alternatives (docs/method/hlip.md#as-coded-switches)
  preset: cimpc             # paper_code: every switch as the paper's code has it
  lagged_phase: true        # gait clock reads the previous tick's time (as coded)
  base_height: as_coded     # or ankle_corrected
  ik_failure: reuse_previous  # or clamp
  arms: zero                # or standing
  base_angular_velocity: base_reference  # or ik_quaternion (as coded: zero while turning)
  blend_phi: as_coded       # or paper

walker:                     # cimpc's additions to the paper's controller
  plan_turns: true          # footholds and base follow the yaw-rate command
  heading_gain: 1.0         # [1/s] heading hold on the integrated yaw-rate command
  fall_height: 0.1          # [m] torso origin below this is a fall
  log_period: 0.01          # [s] between rows of log.csv

estimator:                  # between the measurement and the controllers (docs/walker.md#state-estimator)
  enabled: true             # (cimpc: the paper has none; false reads the measured state)
  measurement_std: 0.05     # [m, rad, m/s, rad/s] noise of each measured entry
  acceleration_std: 20.0    # [m/s^2, rad/s^2] process noise: unmodelled acceleration
  settle_time: 0.2          # [s] run on the resting robot before the controller starts
