# Three stacked active inference layers, written only as a diagram: the two
# layers of examples/two_layer.yaml with an "intent" layer on top. Every pair of
# neighbours is joined by the same two wires (X.down -> Y.prior, Y.up -> X.below),
# so a deeper controller is more of the same lines, never new C++.
#   intent: beliefs about the intended body twist, pulled to the user's command,
#           no observations; its causal states (G_v = identity) are the twist it
#           hands down: a layer that smooths and holds the command.
#   body:   beliefs about the body twist, observes the gyro, causal states = wheel
#           speeds by the kinematics (eq. 5.15).
#   wheels: beliefs about the wheel speeds, observes the encoders, acts (PWM).
#
#   aidrive run examples/three_level.yaml
diagram: three_level
params:
  r: 0.098
  b: 0.5621
  high_orders: [0.1, 100, 1.0e4, 1.0e6]   # variances of the generalized sensors per order
time:
  duration: 10.0
  solver: cvode-bdf
  rtol: 1.0e-6
  atol: 1.0e-8
blocks:
  cmd: {type: step, time: 0.5, before: [0, 0, 0], after: [0.2, 0, 0.4]}
  intent:
    type: layer
    n_x: 3
    order: 3
    tau: 0.2
    kappa_x: 1.0
    n_v: 3                 # G_v = identity: hand the believed twist down
    kappa_v: 10.0
    c: 0.01                # the message from below slows the causal states (ch. 6.2.2)
    rate: 500
  body:
    type: layer
    n_x: 3
    order: 3
    tau: 0.1
    kappa_x: 1.0
    G_y: [[0, 0, 1]]
    sigma_y: $high_orders
    G_v_kinematics: body_to_wheels
    r: $r
    b: $b
    kappa_v: 10.0
    c: 0.05
    rate: 500
  wheels:
    type: layer
    n_x: 2
    order: 3
    tau: 0.1
    kappa_x: 1.0
    n_y: 2
    sigma_y: [0.01, 100, 1.0e4, 1.0e6]
    n_a: 2
    kappa_a: 0.1
    a_min: -1
    a_max: 1
    rate: 500
  # --- toy robot, as in two_layer.yaml ---
  motors:
    type: state_space
    A: [[-10, 0], [0, -10]]
    B: [[100, 0], [0, 100]]
    C: [[1, 0], [0, 1]]
  kinematics: {type: kinematic_map, direction: wheels_to_body, r: $r, b: $b}
  gyro: {type: selector, indices: [2]}
  encoders: {type: generalizer, order: 3, rate: 20}
  imu: {type: generalizer, order: 3, rate: 70}
wires:
  - cmd.out -> intent.prior
  - intent.down -> body.prior
  - body.up -> intent.below
  - body.down -> wheels.prior
  - wheels.up -> body.below
  - wheels.action -> motors.in
  - motors.out -> kinematics.in
  - kinematics.out -> gyro.in
  - motors.out -> encoders.in
  - encoders.out -> wheels.y
  - gyro.out -> imu.in
  - imu.out -> body.y
log:
  rate: 100
  signals: [cmd.out, kinematics.out, motors.out, intent.mu_x, intent.down, body.mu_x, body.down,
            wheels.mu_x, wheels.action, intent.free_energy, body.free_energy, wheels.free_energy]
plot:
  - {title: "body twist: command, intent handed down, robot", signals: ["cmd.out[0]", "cmd.out[2]", "intent.down[0]", "intent.down[2]", "kinematics.out[0]", "kinematics.out[2]"]}
  - {title: "wheel speeds: body's causal states, wheels' beliefs, measured (rad/s)", signals: [body.down, "wheels.mu_x[0]", "wheels.mu_x[1]", motors.out]}
  - {title: "actions (PWM)", signals: [wheels.action]}
  - {title: "free energy per level", signals: [intent.free_energy, body.free_energy, wheels.free_energy]}
