# One active inference layer driving a toy plant: two wheels, each a first-order
# motor (speed w, PWM command u in [-1, 1]: T w' = -w + K u), measured by
# encoders at 50 Hz. The layer believes the wheel speeds (mu_x), is pulled to
# the commanded speeds (prior) by f = (eta - mu_x)/tau, compares its beliefs with
# the generalized encoder readings (y = generalizer of the samples), and moves
# its actions (PWM) to make the readings match its beliefs: the bottom layer of
# the thesis (ch. 5, eq. 5.10-5.17), with a toy plant instead of the Jackal.
#
#   aidrive run examples/one_layer.yaml
#   aidrive run examples/one_layer.yaml --set layer.kappa_a=0.1 --set cmd.after=[2,-1]
#
# What to look at: layer.mu_x[0..1] (order 0 beliefs) go to the command quickly;
# the measured speeds follow as the actions integrate; free_energy decays to ~0.
diagram: one_layer
time:
  duration: 5.0
  solver: cvode-bdf
  rtol: 1.0e-6
  atol: 1.0e-8
blocks:
  cmd: {type: step, time: 0.5, before: [0, 0], after: [3, 5]}   # rad/s, the prior eta
  motors:
    type: state_space
    A: [[-10, 0], [0, -10]]          # -1/T with T = 0.1 s
    B: [[100, 0], [0, 100]]          # K/T with K = 10 rad/s per unit PWM
    C: [[1, 0], [0, 1]]
  encoders: {type: generalizer, order: 2, rate: 50, method: recursive}
  layer:
    type: layer
    n_x: 2                 # mu_x = [w_L, w_R]
    order: 2               # beliefs carry speed, acceleration and jerk
    tau: 0.1               # thesis ch. 6.2.1
    kappa_x: 0.5
    pi_x: 1                # precision of eps_x on every order (a list gives one per order)
    n_y: 2                 # y = the encoders, G_y = identity (eq. 5.16)
    sigma_y: [0.01, 100, 1.0e4]   # variances per order: the differentiated encoders are noisy
    n_a: 2                 # a = PWM, forward model dy/da = identity: only the sign (eq. 5.17)
    kappa_a: 0.01           # integral-like gain: kappa_a * Pi_y ~ 1 damps the loop; try 0.1
    a_min: -1
    a_max: 1
    rate: 500              # the thesis' 500 Hz loop (forward Euler); remove for continuous
wires:
  - cmd.out -> layer.prior
  - motors.out -> encoders.in
  - encoders.out -> layer.y
  - layer.action -> motors.in
log:
  rate: 100
  signals: [cmd.out, motors.out, layer.mu_x, layer.action, layer.free_energy]
plot:
  - {title: "wheel speeds: command, measured and believed (rad/s)", signals: [cmd.out, motors.out, "layer.mu_x[0]", "layer.mu_x[1]"]}
  - {title: "actions (PWM)", signals: [layer.action]}
  - {title: "free energy", signals: [layer.free_energy]}
