# The thesis' non-hierarchical active inference controller (ch. 4, fig. 4.1, app. A)
# driving the simulated Jackal through its MCU wheel-speed PID (control mode 2): a
# circle on the ground, the command stepping to v = 0.2 m/s, omega = 0.4 rad/s at t = 1 s.
#
#   one layer  beliefs mu = [v_x, v_y, omega], prior = the user's command (eq. 4.1),
#              observations y = [gyro omega, w_L, w_R, acc_x, acc_y] with the g-map of
#              eq. 4.6 (the accelerometer rows zero), each sensor generalized at its own
#              rate (ch. 4.4), actions = wheel-speed commands for the MCU PID through the
#              forward model of eq. 4.16 (dy/da = its transpose), order 0 only (ch. 9.1).
#
# Tuned as in ch. 6.1.2 (docs/tuning.md): beliefs first (kappa_x, tau), then actions (kappa_a).
#
#   aidrive run diagrams/nonhierarchical.yaml                          # circle, on the ground
#   aidrive run diagrams/nonhierarchical.yaml --set plant.on_box=true  # wheels suspended
#   aidrive run diagrams/nonhierarchical.yaml --set cmd.after=[0,0,0.4]   # pivot
diagram: nonhierarchical
params:
  r: 0.098              # wheel radius, m (ch. 3.1); the matrices below are written out from r, b
  b: 0.5621             # virtual width, m (ch. 3.1)
  encoder_rate: 20      # Hz (ch. 3.1); the MCU PID itself runs on full-rate encoders
  imu_rate: 70          # Hz (ch. 3.1)
time:
  duration: 6.0
  rtol: 1.0e-6          # no solver named: the default rule picks rosenbrock3 (a discrete
  atol: 1.0e-8          # output drives the plant; `aidrive check` says so, docs/engine.md)
blocks:
  cmd: {type: step, time: 1.0, before: [0, 0, 0], after: [0.2, 0, 0.4]}   # [v_x, v_y, omega]
  aic:
    type: layer
    include: tuning/loop_500hz.yaml   # rate: 500, the thesis' Euler loop; tuning/loop_continuous.yaml: continuous
    n_x: 3
    order: 3                 # the thesis' embedding order (ch. 9.1)
    tau: 0.1
    kappa_x: 0.5
    sigma_x: 1
    G_y:                     # eq. 4.6: rows gyro, w_L, w_R, acc_x, acc_y
      - [0, 0, 1]
      - [10.204081632653061, 0, -2.8678571428571426]   # [1/(r alpha), 0, -b/(2 r alpha)]
      - [10.204081632653061, 0, 2.8678571428571426]    # [1/(r alpha), 0,  b/(2 r alpha)]
      - [0, 0, 0]
      - [0, 0, 0]
    sigma_y: [100, 10, 10, 1.0e4, 1.0e4,        # order 0: the gyro barely counts (see docs/tuning.md)
              1.0e6, 1.0e6, 1.0e6, 1.0e6, 1.0e6, # higher orders tuned away (ch. 6.1.1)
              1.0e10, 1.0e10, 1.0e10, 1.0e10, 1.0e10,
              1.0e14, 1.0e14, 1.0e14, 1.0e14, 1.0e14]
    dy_da:                   # eq. 4.16 transposed: how the wheel commands move y
      - [-0.17434620174346202, 0.17434620174346202]   # gyro: r alpha / b [-1, 1]
      - [1, 0]
      - [0, 1]
      - [0, 0]
      - [0, 0]
    kappa_a: 120
  mu: {type: selector, indices: [0, 1, 2]}                     # order 0 of the beliefs
  expected_wheels: {type: kinematic_map, direction: body_to_wheels, r: $r, b: $b}   # g(mu), rows 2-3
  gen_imu: {type: generalizer, order: 3, rate: $imu_rate}      # [gyro, acc_x, acc_y] x 4 orders
  gen_enc: {type: generalizer, order: 3, rate: $encoder_rate}  # [w_L, w_R] x 4 orders
  sensors: {type: mux, sizes: [12, 8]}
  y:                         # reorder into the layer's order-major y~ = [gyro, w_L, w_R, acc_x, acc_y] per order
    type: selector
    indices: [0, 12, 13, 1, 2,  3, 14, 15, 4, 5,  6, 16, 17, 7, 8,  9, 18, 19, 10, 11]
  plant: {type: jackal_sim, include: plants/jackal.yaml, mode: velocity,
          encoder_rate: $encoder_rate, imu_rate: $imu_rate}
wires:
  - cmd.out -> aic.prior
  - aic.action -> plant.command
  - plant.imu -> gen_imu.in
  - plant.encoders -> gen_enc.in
  - gen_imu.out -> sensors.in1
  - gen_enc.out -> sensors.in2
  - sensors.out -> y.in
  - y.out -> aic.y
  - aic.mu_x -> mu.in
  - mu.out -> expected_wheels.in
log:
  rate: 500
  signals: [cmd.out, "plant.truth?", plant.encoders, plant.imu, aic.mu_x, expected_wheels.out, aic.action,
            "plant.recorded_command?", aic.free_energy]
plot:   # the panels of the thesis' fig. 7.1-7.4
  - {title: "body: gyro omega, true omega and v_x, beliefs mu (omega, v_x) and prior (rad/s, m/s)",
     signals: ["plant.imu[0]", "plant.truth[2]?", "plant.truth[0]?", "aic.mu_x[2]", "aic.mu_x[0]", "cmd.out[2]", "cmd.out[0]"]}
  - {title: "wheel speeds (rad/s): encoders and the beliefs mapped to wheels by eq. 4.6",
     signals: [plant.encoders, expected_wheels.out]}
  - {title: "motor commands: wheel speeds to the MCU PID (rad/s); replay: the recorded ones too",
     signals: [aic.action, "plant.recorded_command?"]}
  - {title: "free energy", signals: [aic.free_energy]}
