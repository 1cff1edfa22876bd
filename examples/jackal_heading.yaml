# The heading in the beliefs: a nonlinear top layer steers the simulated Jackal to a
# commanded heading and speed (docs/active_inference.md, "Nonlinear models").
# The thesis' top layer believes in the body twist only (eq. 5.6); this one believes
# in [v, omega, heading] of a unicycle and sees the robot's world velocity, which is
# the body velocity turned by the heading, so its model is nonlinear:
#
#   f    = [(eta_v - v)/T,                          the speed is pulled to the command
#           (K (eta_heading - heading) - omega)/T,  the turn rate to K times the heading error
#           omega]                                  the heading turns at omega
#   g_y  = [omega,                                  the gyro (eq. 5.14)
#           heading,                                the pose sensor's heading
#           v cos(heading), v sin(heading)]         the world velocity
#   g_v  = [(v - omega b/2)/r, (v + omega b/2)/r]   the wheel speeds (eq. 5.15 without v_y)
#
# The heading and the world velocity come from an external pose sensor (e.g. motion
# capture; here the simulator's true x, y, heading sampled at 50 Hz and generalized by
# backward differences: order k of the velocity is order k + 1 of the position). The
# heading observation keeps the heading belief on the robot: without it the prior in
# f pulls the belief to the commanded heading (dF/dmu of eps_x) and the robot turns
# slowly (with the world velocity alone: 0.6 of the 1 rad 5 s after the command). The bottom layer and the other sensors are those of diagrams/hierarchical.yaml;
# the layers run at 500 Hz.
# What it does: from rest at heading 0, the command [0.2 m/s, -, 1 rad] at t = 1 s;
# the robot turns to 1 rad while speeding up (within 0.03 rad after 4 s) and then
# drives straight along it at 0.2 m/s, the heading belief on the true heading
# (tests/ai/jackal_heading.cpp).
#
#   aidrive run examples/jackal_heading.yaml
#   aidrive run examples/jackal_heading.yaml --set cmd.after=[0.2,0,-1.5]   # turn right
#   aidrive run examples/jackal_heading.yaml --set params.K=0.5             # turn more gently
diagram: jackal_heading
params:
  r: 0.098              # wheel radius, m (ch. 3.1)
  b: 0.5621             # virtual width, m (ch. 3.1)
  T: 0.1                # s, time constant of the belief dynamics (the thesis' tau)
  K: 1.0                # rad/s per rad: turn rate the model expects per heading error
  encoder_rate: 20      # Hz (ch. 3.1)
  imu_rate: 70          # Hz (ch. 3.1)
  position_rate: 50     # Hz, the external position sensor
time:
  duration: 8.0
  solver: cvode-bdf
  rtol: 1.0e-6
  atol: 1.0e-8
blocks:
  cmd: {type: step, time: 1.0, before: [0, 0, 0], after: [0.2, 0, 1.0]}   # [v, -, heading]
  top:
    type: layer
    include: ../diagrams/tuning/loop_500hz.yaml
    n_x: 3                   # [v, omega, heading]
    order: 2
    f: ["(eta[0] - mu[0]) / T", "(K * (eta[2] - mu[2]) - mu[1]) / T", "mu[1]"]
    kappa_x: 0.05            # 0.1 diverges: forward Euler at 500 Hz (docs/active_inference.md)
    sigma_x: 0.02
    g_y: ["mu[1]", "mu[2]", "mu[0] * cos(mu[2])", "mu[0] * sin(mu[2])"]   # gyro, heading, world velocity
    sigma_y: [0.002, 0.001, 0.01, 0.01, 1.0e4, 1.0e4, 1.0e4, 1.0e4, 1.0e8, 1.0e8, 1.0e8, 1.0e8]
    g_v: ["(mu[0] - b / 2 * mu[1]) / r", "(mu[0] + b / 2 * mu[1]) / r"]   # eq. 5.15
    pi_v: 3
    kappa_v: 20
    c: 0.05
  bottom:
    type: layer
    include: ../diagrams/tuning/loop_500hz.yaml
    n_x: 2
    order: 3
    tau: 0.1
    kappa_x: 0.5
    sigma_x: 1
    n_y: 2                   # the encoders (eq. 5.16)
    sigma_y: [0.1, 1.0e4, 1.0e8, 1.0e12]
    n_a: 2                   # PWM (eq. 5.17)
    kappa_a: 0.1
    a_min: -1
    a_max: 1
  gyro: {type: selector, indices: [0]}                       # imu = [gyro, acc_x, acc_y]
  gen_imu: {type: generalizer, order: 2, rate: $imu_rate}
  position: {type: selector, indices: [5, 6, 7]}             # truth: x, y, heading
  gen_pos: {type: generalizer, order: 3, rate: $position_rate}
  sensors: {type: mux, sizes: [3, 12]}                       # [gyro~ (3), pose~ (12)]
  # y~ order-major: [gyro, heading, x', y'], [gyro', heading', x'', y''], [gyro'', heading'', x''', y''']
  top_y: {type: selector, indices: [0, 5, 6, 7, 1, 8, 9, 10, 2, 11, 12, 13]}
  gen_enc: {type: generalizer, order: 3, rate: $encoder_rate}
  plant: {type: jackal_sim, include: ../diagrams/plants/jackal.yaml, mode: pwm,
          encoder_rate: $encoder_rate, imu_rate: $imu_rate}
wires:
  - cmd.out -> top.prior
  - top.down -> bottom.prior
  - bottom.up -> top.below
  - bottom.action -> plant.command
  - plant.encoders -> gen_enc.in
  - gen_enc.out -> bottom.y
  - plant.imu -> gyro.in
  - gyro.out -> gen_imu.in
  - plant.truth -> position.in
  - position.out -> gen_pos.in
  - gen_imu.out -> sensors.in1
  - gen_pos.out -> sensors.in2
  - sensors.out -> top_y.in
  - top_y.out -> top.y
log:
  rate: 100
  signals: [cmd.out, plant.truth, top.mu_x, top.down, bottom.mu_x, bottom.action,
            top.free_energy, bottom.free_energy]
plot:
  - {title: "heading (rad): command, belief and robot", signals: ["cmd.out[2]", "top.mu_x[2]", "plant.truth[7]"]}
  - {title: "speed (m/s) and turn rate (rad/s): beliefs and robot",
     signals: ["top.mu_x[0]", "plant.truth[0]", "top.mu_x[1]", "plant.truth[2]"]}
  - {title: "wheel speeds (rad/s): causal states and beliefs", signals: [top.down, "bottom.mu_x[0]", "bottom.mu_x[1]"]}
  - {title: "PWM [left, right]", signals: [bottom.action]}
  - {title: "path on the ground (m): y against x", x: "plant.truth[5]", signals: ["plant.truth[6]"]}
