# A branching hierarchy (the thesis' own proposal, ch. 8): one body-velocity layer
# drives two lower layers, the left and the right wheel pair of the simulated
# Jackal, each its own active inference layer with its own encoder and its own PWM.
# The thesis could only stack one layer on another (ch. 5.3) because the causal
# states lived inside the layer; here they are a block of their own, `causal_state`,
# with the prior g_v(mu_x) = body_to_wheels mu_x from the top (eq. 5.2, 5.15), one
# share of mu_v = [w_L, w_R] per child as its prior (eq. 5.11), and each child's
# message up weighted by its own c (eq. 5.4, 6.1).
#
#   top        beliefs mu_x = [v_x, v_y, omega] (eq. 5.6), prior = the command (eq. 5.7),
#              y = the gyro (eq. 5.9, 5.14); external_causes: its dF/dmu_x gets the
#              causal-state block's dF_v/dmu_x (eq. 5.5) on the input `causes`.
#   wheels     causal_state: mu_v = [w_L, w_R] (eq. 5.8), children [[0], [1]].
#   left/right beliefs mu_x = [w] (eq. 5.10), prior = their share of mu_v (eq. 5.11),
#              y = their encoder (eq. 5.13, 5.16), action = their PWM (eq. 5.12, 5.17).
#
# Tuned as diagrams/hierarchical.yaml, whose bottom layer's two wheels do not
# interact (G_y = I, dy/da = I, diagonal precisions): split into two one-wheel
# layers, this diagram computes the same controller (tests/ai/branching.cpp checks
# it to 1e-9); retune one side (e.g. --set left.kappa_a=0.05) and the two differ.
#
#   aidrive run examples/branching_jackal.yaml                              # circle
#   aidrive run examples/branching_jackal.yaml --set cmd.after=[0,0,0.4]    # pivot
#   aidrive run examples/branching_jackal.yaml --set plant.on_box=true      # wheels suspended
diagram: branching_jackal
params:
  r: 0.098              # wheel radius, m (ch. 3.1)
  b: 0.5621             # virtual width, m (ch. 3.1)
  encoder_rate: 20      # Hz (ch. 3.1)
  imu_rate: 70          # Hz (ch. 3.1)
time:
  duration: 6.0
  rtol: 1.0e-6          # no solver named: rosenbrock3 by the default rule, as diagrams/hierarchical.yaml
  atol: 1.0e-8
blocks:
  cmd: {type: step, time: 1.0, before: [0, 0, 0], after: [0.2, 0, 0.4]}   # [v_x, v_y, omega]
  top:
    type: layer
    include: ../diagrams/tuning/loop_500hz.yaml   # rate: 500, the thesis' Euler loop
    n_x: 3
    order: 3
    tau: 0.1
    kappa_x: 0.1
    sigma_x: 0.02
    G_y: [[0, 0, 1]]                         # the gyro measures omega (eq. 5.14)
    sigma_y: [0.002, 1.0e4, 1.0e8, 1.0e12]
    external_causes: true                    # its causal states are the block `wheels`
  wheels:
    type: causal_state
    include: ../diagrams/tuning/loop_500hz.yaml
    n_x: 3
    order: 3
    G_v_kinematics: body_to_wheels           # g_v(mu_x), eq. 5.15
    r: $r
    b: $b
    pi_v: 3
    kappa_v: 20
    children: [[0], [1]]                     # left takes w_L, right takes w_R
    c: [0.05, 0.05]                          # eq. 6.1, one per child
  left:
    type: layer
    include: ../diagrams/tuning/loop_500hz.yaml
    n_x: 1
    order: 3
    tau: 0.1
    kappa_x: 0.5
    sigma_x: 1
    n_y: 1                                   # the left encoder
    sigma_y: [0.1, 1.0e4, 1.0e8, 1.0e12]
    n_a: 1                                   # the left PWM
    kappa_a: 0.1
    a_min: -1
    a_max: 1
  right:
    type: layer
    include: ../diagrams/tuning/loop_500hz.yaml
    n_x: 1
    order: 3
    tau: 0.1
    kappa_x: 0.5
    sigma_x: 1
    n_y: 1                                   # the right encoder
    sigma_y: [0.1, 1.0e4, 1.0e8, 1.0e12]
    n_a: 1                                   # the right PWM
    kappa_a: 0.1
    a_min: -1
    a_max: 1
  pwm: {type: mux, sizes: [1, 1]}                          # [left, right]
  gyro: {type: selector, indices: [0]}                     # imu = [gyro, acc_x, acc_y]
  gen_imu: {type: generalizer, order: 3, rate: $imu_rate}
  gen_enc: {type: generalizer, order: 3, rate: $encoder_rate}   # [w_L, w_R] per order
  enc_left: {type: selector, indices: [0, 2, 4, 6]}        # orders 0..3 of w_L
  enc_right: {type: selector, indices: [1, 3, 5, 7]}       # orders 0..3 of w_R
  plant: {type: jackal_sim, include: ../diagrams/plants/jackal.yaml, mode: pwm,
          encoder_rate: $encoder_rate, imu_rate: $imu_rate}
wires:
  - cmd.out -> top.prior
  - top.mu_x -> wheels.mu_x           # the prior of the causal states, g_v(mu_x)
  - wheels.grad_mu_x -> top.causes    # and its gradient back to the top's beliefs
  - wheels.down0 -> left.prior
  - left.up -> wheels.below0
  - wheels.down1 -> right.prior
  - right.up -> wheels.below1
  - left.action -> pwm.in1
  - right.action -> pwm.in2
  - pwm.out -> plant.command
  - plant.encoders -> gen_enc.in
  - gen_enc.out -> enc_left.in
  - gen_enc.out -> enc_right.in
  - enc_left.out -> left.y
  - enc_right.out -> right.y
  - plant.imu -> gyro.in
  - gyro.out -> gen_imu.in
  - gen_imu.out -> top.y
log:
  rate: 500
  signals: [cmd.out, plant.truth, plant.encoders, top.mu_x, wheels.mu_v, left.mu_x, right.mu_x,
            pwm.out, top.free_energy, wheels.free_energy, left.free_energy, right.free_energy]
plot:
  - {title: "body twist: command, beliefs and robot (v_x m/s, omega rad/s)",
     signals: ["cmd.out[0]", "cmd.out[2]", "top.mu_x[0]", "top.mu_x[2]", "plant.truth[0]", "plant.truth[2]"]}
  - {title: "wheel speeds (rad/s): causal states, each side's beliefs, encoders",
     signals: ["wheels.mu_v[0]", "wheels.mu_v[1]", "left.mu_x[0]", "right.mu_x[0]", plant.encoders]}
  - {title: "PWM [left, right]", signals: [pwm.out]}
  - {title: "free energy (log scale)",
     signals: [top.free_energy, wheels.free_energy, left.free_energy, right.free_energy], scale: log}
  - {title: "path on the ground (m): y against x", x: "plant.truth[5]", signals: ["plant.truth[6]"]}
