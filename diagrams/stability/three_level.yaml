# A three-level stack written from docs/active_inference.md ("Stacking layers"),
# the layers of examples/three_level.yaml with continuous beliefs (CVODE), order 2,
# tau 0.5 on every level and c = 0.5, the toy robot of examples/two_layer.yaml.
# `high_orders` is the precision of the higher orders of the beliefs and causal
# states (pi_x and pi_v on orders 1 and 2): 0.01, "tuned away" as the thesis tunes
# its sensor orders, leaves a slowly
# growing mode; 1 on every order settles (docs/stability.md).
#   aidrive stability diagrams/stability/three_level.yaml --at 20
#   aidrive stability diagrams/stability/three_level.yaml --at 20 --set params.high_orders=1
diagram: three_level_precisions
params:
  r: 0.098
  b: 0.5621
  high_orders: 0.01
  pi_x: [1, $high_orders, $high_orders]
time:
  duration: 60.0
  solver: cvode-bdf
  rtol: 1.0e-6
  atol: 1.0e-8
blocks:
  cmd: {type: step, time: 0.5, before: [0, 0, 0], after: [0.2, 0, 0.4]}
  intent:
    type: layer
    n_x: 3
    order: 2
    tau: 0.5
    kappa_x: 1.0
    pi_x: $pi_x
    n_v: 3
    kappa_v: 10.0
    c: 0.5
    pi_v: $pi_x
  body:
    type: layer
    n_x: 3
    order: 2
    tau: 0.5
    kappa_x: 1.0
    pi_x: $pi_x
    G_y: [[0, 0, 1]]
    sigma_y: [0.1, 100, 1.0e4]
    G_v_kinematics: body_to_wheels
    r: $r
    b: $b
    kappa_v: 10.0
    c: 0.5
    pi_v: $pi_x
  wheels:
    type: layer
    n_x: 2
    order: 2
    tau: 0.5
    kappa_x: 1.0
    pi_x: $pi_x
    n_y: 2
    sigma_y: [0.01, 100, 1.0e4]
    n_a: 2
    kappa_a: 0.1
    a_min: -1
    a_max: 1
  motors:
    type: state_space
    A: [[-10, 0], [0, -10]]
    B: [[100, 0], [0, 100]]
    C: [[1, 0], [0, 1]]
  kinematics: {type: kinematic_map, direction: wheels_to_body, r: $r, b: $b}
  gyro: {type: selector, indices: [2]}
  encoders: {type: generalizer, order: 2, rate: 20}
  imu: {type: generalizer, order: 2, rate: 70}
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
  rate: 20
  signals: [cmd.out, kinematics.out, motors.out, intent.mu_x, body.mu_x, wheels.mu_x, wheels.action]
