# The toy of `aidrive tune` (docs/tuning-auto.md, tests/analysis/tune_toy.cpp): one
# active inference layer (beliefs, one encoder, one action) driving a first-order motor
# (T w' = -w + K u, T = 0.1 s, K = 10), a unit step of the commanded speed at 0.2 s.
# Its action rate kappa_a trades a slow response (small) against ringing (large).
#
#   aidrive run examples/tune/first_order.yaml --set layer.kappa_a=0.01
diagram: first_order
time:
  duration: 2.0
  solver: euler
  step: 0.004
blocks:
  cmd: {type: step, time: 0.2, before: [0], after: [1]}
  motor: {type: state_space, A: [[-10]], B: [[100]], C: [[1]]}   # -1/T, K/T
  encoder: {type: generalizer, order: 1, rate: 50, method: recursive}
  layer:
    type: layer
    n_x: 1
    order: 1
    tau: 0.1
    kappa_x: 0.5
    pi_x: 1
    n_y: 1
    sigma_y: [0.01, 100]
    n_a: 1
    kappa_a: 0.003
    a_min: -1
    a_max: 1
    rate: 250
wires:
  - cmd.out -> layer.prior
  - motor.out -> encoder.in
  - encoder.out -> layer.y
  - layer.action -> motor.in
log:
  rate: 50
  signals: [cmd.out, motor.out, layer.mu_x, layer.action]
plot:
  - {title: "speed: command, measured, believed", signals: [cmd.out, motor.out, "layer.mu_x[0]"]}
  - {title: "action (PWM)", signals: [layer.action]}
