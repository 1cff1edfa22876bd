# Two stacked active inference layers (the thesis' hierarchical controller, ch. 5,
# fig. 5.4) on a toy skid-steer robot, joined by exactly two wires:
#   top.down -> bottom.prior   (the top's causal states are the bottom's prior)
#   bottom.up -> top.below     (the bottom's prediction error goes back up)
# Top layer: beliefs about the body twist mu_x = [v_x, v_y, omega] (eq. 5.6),
# prior = the user's command (eq. 5.7), observation = the gyro (eq. 5.9, 5.14),
# causal states mu_v = [w_L, w_R] expected from the twist by the kinematics
# (G_v = body_to_wheels, eq. 5.15). Bottom layer: beliefs about the wheel speeds,
# observations = encoders (eq. 5.13, 5.16), actions = PWM with a sign-only forward
# model (eq. 5.17).
# The toy robot: two first-order motors (T w' = -w + K u), the kinematics of
# eq. 4.2 from wheels to body without slip, encoders at 20 Hz and a gyro at 70 Hz
# (the thesis' sensor rates), both generalized by backward differences.
#
#   aidrive run examples/two_layer.yaml
#   aidrive run examples/two_layer.yaml --set top.c=1      # the plain gradient: slow mu_v
#   aidrive run examples/two_layer.yaml --set cmd.after=[0,0,0.4]   # pivot on the spot
diagram: two_layer
params:
  r: 0.098       # wheel radius, m
  b: 0.5621      # virtual width, m (ch. 3.1)
time:
  duration: 8.0
  solver: cvode-bdf
  rtol: 1.0e-6
  atol: 1.0e-8
blocks:
  cmd: {type: step, time: 0.5, before: [0, 0, 0], after: [0.2, 0, 0.4]}   # circle: v, omega
  # --- controller ---
  top:
    type: layer
    n_x: 3
    order: 3                  # the thesis' embedding order
    tau: 0.1
    kappa_x: 1.0
    sigma_x: 1                # variance of eps_x, every order
    G_y: [[0, 0, 1]]          # the gyro measures omega
    sigma_y: [0.1, 100, 1.0e4, 1.0e6]  # variances per order: differentiated sensors tuned away
    G_v_kinematics: body_to_wheels     # mu_v expected from mu_x by eq. 4.6 / 5.15
    r: $r
    b: $b
    sigma_v: [1, 100, 1.0e4, 1.0e6]
    kappa_v: 10.0
    c: 0.05                   # the thesis' fix of the causal state convergence (eq. 6.1)
    rate: 500
  bottom:
    type: layer
    n_x: 2
    order: 3
    tau: 0.1                  # thesis ch. 6.2.1
    kappa_x: 1.0
    sigma_x: 1
    n_y: 2                    # the encoders, G_y = identity
    sigma_y: [0.01, 100, 1.0e4, 1.0e6]
    n_a: 2                    # PWM, dy/da = identity (sign only)
    kappa_a: 0.1              # thesis ch. 6.2.1; the 20 Hz encoders make larger gains ring
    a_min: -1
    a_max: 1
    rate: 500
  # --- toy robot ---
  motors:
    type: state_space
    A: [[-10, 0], [0, -10]]   # T = 0.1 s
    B: [[100, 0], [0, 100]]   # K = 10 rad/s per unit PWM
    C: [[1, 0], [0, 1]]
  body: {type: kinematic_map, direction: wheels_to_body, r: $r, b: $b}
  gyro: {type: selector, indices: [2]}
  encoders: {type: generalizer, order: 3, rate: 20}
  imu: {type: generalizer, order: 3, rate: 70}
wires:
  - cmd.out -> top.prior
  - top.down -> bottom.prior
  - bottom.up -> top.below
  - bottom.action -> motors.in
  - motors.out -> body.in
  - body.out -> gyro.in
  - motors.out -> encoders.in
  - encoders.out -> bottom.y
  - gyro.out -> imu.in
  - imu.out -> top.y
log:
  rate: 100
  signals: [cmd.out, body.out, motors.out, top.mu_x, top.down, bottom.mu_x, bottom.action,
            top.free_energy, bottom.free_energy]
plot:
  - {title: "body twist: command and robot (v_x m/s, omega rad/s)", signals: ["cmd.out[0]", "cmd.out[2]", "body.out[0]", "body.out[2]"]}
  - {title: "wheel speeds: top's causal states, bottom's beliefs, measured (rad/s)", signals: [top.down, "bottom.mu_x[0]", "bottom.mu_x[1]", motors.out]}
  - {title: "actions (PWM)", signals: [bottom.action]}
  - {title: "free energy", signals: [top.free_energy, bottom.free_energy]}
