# A nonlinear generative model: an active inference layer perceives a damped
# pendulum through a nonlinear sensor (docs/active_inference.md, "Nonlinear models").
#   plant    an `expression` block: theta'' = -g/l sin(theta) - d theta', from theta = 1.2 rad
#   sensor   the bob's horizontal position l sin(theta) (no angle sensor),
#            generalized at 100 Hz
#   layer    beliefs mu_x = [theta, omega] with the pendulum's own dynamics as f and
#            g_y = l sin(theta): it recovers the angle and the angular velocity from
#            the position alone, starting from theta = 0.5, omega = 0 (after 2 s within
#            0.04 rad and 0.2 rad/s of the truth, swinging at 1 rad and 4 rad/s)
#
#   aidrive run examples/nonlinear_pendulum.yaml
#   aidrive run examples/nonlinear_pendulum.yaml --set params.d=0.5   # more damping, plant and model
diagram: nonlinear_pendulum
params:
  g: 9.81   # m/s^2
  l: 0.5    # m
  d: 0.2    # 1/s, damping
time:
  duration: 8.0
  solver: cvode-bdf
  rtol: 1.0e-6
  atol: 1.0e-8
blocks:
  pendulum:
    type: expression
    inputs: []
    dx: ["x[1]", "-g / l * sin(x[0]) - d * x[1]"]
    x0: [1.2, 0]
    y: ["x[0]", "x[1]", "l * sin(x[0])"]     # truth: theta, omega; sensor: l sin(theta)
  sensor: {type: selector, indices: [2]}
  gen: {type: generalizer, order: 2, rate: 100}
  no_prior: {type: constant, value: [0, 0]}
  belief:
    type: layer
    n_x: 2
    order: 2
    f: ["mu[1]", "-g / l * sin(mu[0]) - d * mu[1]"]
    g_y: ["l * sin(mu[0])"]
    sigma_x: [0.01, 1.0e4, 1.0e8]   # a firm model on order 0, the higher orders tuned away
    sigma_y: [1.0e-4, 1.0e-2, 1]     # the generalized sensor: position, its difference, ...
    kappa_x: 50
    mu_x0: [0.5, 0]
wires:
  - pendulum.y -> sensor.in
  - sensor.out -> gen.in
  - gen.out -> belief.y
  - no_prior.out -> belief.prior
log:
  rate: 100
  signals: [pendulum.y, belief.mu_x, belief.free_energy]
plot:
  - {title: "angle: true and believed (rad)", signals: ["pendulum.y[0]", "belief.mu_x[0]"]}
  - {title: "angular velocity: true and believed (rad/s)", signals: ["pendulum.y[1]", "belief.mu_x[1]"]}
  - {title: "free energy", signals: [belief.free_energy], scale: log}
