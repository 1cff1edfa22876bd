# The thesis' hierarchical active inference controller (ch. 5, fig. 5.4) driving the
# simulated Jackal in open-loop PWM (control mode 3): a circle on the ground, the
# command stepping to v = 0.2 m/s, omega = 0.4 rad/s at t = 1 s.
#
#   top     beliefs mu_x = [v_x, v_y, omega] (eq. 5.6), prior = the user's command
#           (eq. 5.7), observation y = the gyro (eq. 5.9, g_y of eq. 5.14), causal
#           states mu_v = [w_L, w_R] (eq. 5.8) expected from mu_x by the kinematics
#           (g_v of eq. 5.15); its causal states are the bottom layer's prior.
#   bottom  beliefs mu_x = [w_L, w_R] (eq. 5.10), prior = top's mu_v (eq. 5.11),
#           observations = the 20 Hz encoders (eq. 5.13, g_y = I, eq. 5.16), actions
#           = PWM with the sign-only forward model dy/da = I (eq. 5.12, 5.17).
#
# Tuned bottom-up as in ch. 6.1.3 (docs/tuning.md): the bottom layer alone first
# (diagrams/tuning/bottom_layer.yaml), then the top's beliefs, then the causal states
# (kappa_v, c: diagrams/tuning/causal_study.yaml).
#
#   aidrive run diagrams/hierarchical.yaml                              # circle, on the ground
#   aidrive run diagrams/hierarchical.yaml --set plant.on_box=true      # wheels suspended
#   aidrive run diagrams/hierarchical.yaml --set cmd.after=[0,0,0.4]    # pivot
#   aidrive run diagrams/hierarchical.yaml --set params.encoder_rate=100   # faster encoders
#   aidrive run diagrams/hierarchical.yaml --set top.c=1 --set plant.on_box=true   # ch. 6.2.2
#   aidrive run diagrams/hierarchical.yaml \
#     --set top.include=tuning/loop_continuous.yaml --set bottom.include=tuning/loop_continuous.yaml
#                                                   # continuous beliefs (CVODE) instead of 500 Hz Euler
diagram: hierarchical
params:
  r: 0.098              # wheel radius, m (ch. 3.1)
  b: 0.5621             # virtual width, m (ch. 3.1)
  encoder_rate: 20      # Hz: the encoders as ROS sees them (ch. 3.1); plant and generalizer agree
  imu_rate: 70          # Hz (ch. 3.1)
time:
  duration: 6.0
  rtol: 1.0e-6          # no solver named: the default rule picks rosenbrock3 (a discrete
  atol: 1.0e-8          # output drives the plant; `aidrive check` says so, docs/engine.md)
blocks:
  cmd: {type: step, time: 1.0, before: [0, 0, 0], after: [0.2, 0, 0.4]}   # [v_x, v_y, omega]
  top:
    type: layer
    include: tuning/loop_500hz.yaml   # rate: 500, the thesis' Euler loop; tuning/loop_continuous.yaml: continuous
    n_x: 3
    order: 3                 # the thesis' embedding order (ch. 9.1)
    tau: 0.1
    kappa_x: 0.1
    sigma_x: 0.02            # a firm prior: the twist beliefs follow the command, not the wheels
    G_y: [[0, 0, 1]]         # the gyro measures omega (eq. 5.14)
    sigma_y: [0.002, 1.0e4, 1.0e8, 1.0e12]   # differentiated gyro orders tuned away (ch. 6.1.1)
    G_v_kinematics: body_to_wheels           # g_v(mu_x), eq. 5.15
    r: $r
    b: $b
    pi_v: 3                  # precision of eps_v (variance 1/3)
    kappa_v: 20
    c: 0.05                  # the thesis' coefficient on the message from below (eq. 6.1)
  bottom:
    type: layer
    include: tuning/loop_500hz.yaml   # rate: 500, the thesis' Euler loop; tuning/loop_continuous.yaml: continuous
    n_x: 2
    order: 3
    tau: 0.1                 # ch. 6.2.1: tau -> 0.1
    kappa_x: 0.5             # ch. 6.2.1: kappa_x -> 0.5
    sigma_x: 1
    n_y: 2                   # the encoders, g_y = I (eq. 5.16)
    sigma_y: [0.1, 1.0e4, 1.0e8, 1.0e12]
    n_a: 2                   # PWM, dy/da = I (eq. 5.17)
    kappa_a: 0.1             # ch. 6.2.1: kappa_a ~ 0.1
    a_min: -1
    a_max: 1
  gyro: {type: selector, indices: [0]}                     # imu = [gyro, acc_x, acc_y]
  gen_imu: {type: generalizer, order: 3, rate: $imu_rate}  # eq. 4.23 at the sensor rate
  gen_enc: {type: generalizer, order: 3, rate: $encoder_rate}
  plant: {type: jackal_sim, include: plants/jackal.yaml, mode: pwm,
          encoder_rate: $encoder_rate, imu_rate: $imu_rate}
wires:
  - cmd.out -> top.prior
  - top.down -> bottom.prior        # the top's causal states are the bottom's prior
  - bottom.up -> top.below          # the bottom's prediction error goes back up
  - bottom.action -> plant.command
  - plant.encoders -> gen_enc.in
  - gen_enc.out -> bottom.y
  - plant.imu -> gyro.in
  - gyro.out -> gen_imu.in
  - gen_imu.out -> top.y
log:
  rate: 500
  signals: [cmd.out, "plant.truth?", plant.encoders, plant.imu, top.mu_x, top.mu_v, top.free_energy,
            bottom.mu_x, bottom.action, "plant.recorded_command?", bottom.free_energy]
plot:   # the panels of the thesis' fig. 7.5-7.8
  - {title: "top layer: gyro omega, true omega, beliefs mu_x (v_x, omega) and prior (rad/s, m/s)",
     signals: ["plant.imu[0]", "plant.truth[2]?", "top.mu_x[0]", "top.mu_x[2]", "cmd.out[0]", "cmd.out[2]"]}
  - {title: "wheel speeds (rad/s): causal states mu_v of the top, beliefs mu_x of the bottom, encoders",
     signals: ["top.mu_v[0]", "top.mu_v[1]", "bottom.mu_x[0]", "bottom.mu_x[1]", plant.encoders]}
  - {title: "motor commands (PWM); replay: the recorded ones too", signals: [bottom.action, "plant.recorded_command?"]}
  - {title: "free energy, top layer (log scale)", signals: [top.free_energy], scale: log}
  - {title: "free energy, bottom layer (log scale)", signals: [bottom.free_energy], scale: log}
  - {title: "path on the ground (m): y against x (simulated plant only)", x: "plant.truth[5]?",
     signals: ["plant.truth[6]?"]}
