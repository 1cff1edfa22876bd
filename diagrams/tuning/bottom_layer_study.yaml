# The thesis' low-level tuning (ch. 6.2.1, fig. 6.1-6.5): the bottom layer alone on the
# box (diagrams/tuning/bottom_layer.yaml), a prior step 0 -> 3 rad/s at t = 1 s, one
# parameter changed at a time around the tuned point (tau 0.1, kappa_x 0.5, kappa_a 0.1,
# 500 Hz), with the thesis' discrete loop (forward Euler at `rate`) and with continuous
# beliefs (CVODE). The sweeps run without sensor noise so that the overlaid responses
# and the 2 % settling times are those of the loop, not of the encoder noise
# (sigma 0.02 rad/s); fig. 6.5 is run with and without it.
#   aidrive study diagrams/tuning/bottom_layer_study.yaml -j1
study: tuning_bottom
title: "Bottom layer tuning (thesis ch. 6.2.1, fig. 6.1-6.5)"
intro: docs/results_intro_tuning_bottom.md
figures: docs/figures
report: docs/results/tuning_bottom.md
logs: runs/tuning_bottom
run_figures: false
defaults:
  diagram: diagrams/tuning/bottom_layer.yaml
  set: [time.duration=3, plant.encoder_noise=0, log.rate=250]
runs:
  - {name: tau-1,    group: "tau (fig. 6.1)", set: [bottom.tau=1]}
  - {name: tau-0.5,  group: "tau (fig. 6.1)", set: [bottom.tau=0.5]}
  - {name: tau-0.2,  group: "tau (fig. 6.1)", set: [bottom.tau=0.2]}
  - {name: tau-0.1,  group: "tau (fig. 6.1)", set: [bottom.tau=0.1]}
  - {name: tau-0.05, group: "tau (fig. 6.1)", set: [bottom.tau=0.05]}
  - {name: kappa_x-0.1, group: "kappa_x (fig. 6.2)", set: [bottom.kappa_x=0.1]}
  - {name: kappa_x-0.2, group: "kappa_x (fig. 6.2)", set: [bottom.kappa_x=0.2]}
  - {name: kappa_x-0.5, group: "kappa_x (fig. 6.2)", set: [bottom.kappa_x=0.5]}
  - {name: kappa_x-1,   group: "kappa_x (fig. 6.2)", set: [bottom.kappa_x=1]}
  - {name: kappa_x-2,   group: "kappa_x (fig. 6.2)", set: [bottom.kappa_x=2]}
  - {name: kappa_a-0.02, group: "kappa_a (fig. 6.3)", set: [bottom.kappa_a=0.02]}
  - {name: kappa_a-0.05, group: "kappa_a (fig. 6.3)", set: [bottom.kappa_a=0.05]}
  - {name: kappa_a-0.1,  group: "kappa_a (fig. 6.3)", set: [bottom.kappa_a=0.1]}
  - {name: kappa_a-0.2,  group: "kappa_a (fig. 6.3)", set: [bottom.kappa_a=0.2]}
  - {name: kappa_a-0.4,  group: "kappa_a (fig. 6.3)", set: [bottom.kappa_a=0.4]}
  - {name: rate-20,  group: "loop rate (fig. 6.4)", set: [bottom.rate=20]}
  - {name: rate-20-tau-0.25, group: "loop rate (fig. 6.4)", set: [bottom.rate=20, bottom.tau=0.25]}
  - {name: rate-50,  group: "loop rate (fig. 6.4)", set: [bottom.rate=50]}
  - {name: rate-100, group: "loop rate (fig. 6.4)", set: [bottom.rate=100]}
  - {name: rate-200, group: "loop rate (fig. 6.4)", set: [bottom.rate=200]}
  - {name: rate-500, group: "loop rate (fig. 6.4)", set: [bottom.rate=500]}
  - {name: cvode-tau-1,    group: "tau, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.tau=1]}
  - {name: cvode-tau-0.5,  group: "tau, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.tau=0.5]}
  - {name: cvode-tau-0.2,  group: "tau, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.tau=0.2]}
  - {name: cvode-tau-0.1,  group: "tau, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.tau=0.1]}
  - {name: cvode-tau-0.05, group: "tau, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.tau=0.05]}
  - {name: cvode-kappa_x-0.1, group: "kappa_x, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.kappa_x=0.1]}
  - {name: cvode-kappa_x-0.2, group: "kappa_x, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.kappa_x=0.2]}
  - {name: cvode-kappa_x-0.5, group: "kappa_x, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.kappa_x=0.5]}
  - {name: cvode-kappa_x-1,   group: "kappa_x, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.kappa_x=1]}
  - {name: cvode-kappa_x-2,   group: "kappa_x, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.kappa_x=2]}
  - {name: cvode-kappa_a-0.02, group: "kappa_a, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.kappa_a=0.02]}
  - {name: cvode-kappa_a-0.05, group: "kappa_a, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.kappa_a=0.05]}
  - {name: cvode-kappa_a-0.1,  group: "kappa_a, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.kappa_a=0.1]}
  - {name: cvode-kappa_a-0.2,  group: "kappa_a, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.kappa_a=0.2]}
  - {name: cvode-kappa_a-0.4,  group: "kappa_a, continuous beliefs (CVODE)", set: [bottom.include=loop_continuous.yaml, bottom.kappa_a=0.4]}
  - {name: prior-steps, group: "tuned: prior 3 -> 5 -> 3 rad/s (fig. 6.5)", figure: true,
     set: [time.duration=10, plant.encoder_noise=0.02, log.rate=500]}
  - {name: prior-steps-cvode, group: "tuned: prior 3 -> 5 -> 3 rad/s (fig. 6.5)",
     set: [time.duration=10, plant.encoder_noise=0.02, log.rate=500, bottom.include=loop_continuous.yaml]}
compare:
  - {title: "left encoder (rad/s)", signals: ["plant.encoders[0]"], range: [-0.5, 5.5]}
  - {title: "left belief mu_x (rad/s)", signals: ["bottom.mu_x[0]"], range: [-0.5, 5.5]}
  - {title: "left motor command (PWM)", signals: ["bottom.action[0]"], range: [-0.1, 0.4]}
  - {title: "free energy", signals: [bottom.free_energy], range: [0, 100]}
metrics:
  - {name: "rise [s]", kind: rise_time, signal: "plant.encoders[0]", from: 1.0, target: 3}
  - {name: "settling 2% [s]", kind: settling_time, signal: "plant.encoders[0]", from: 1.0, target: 3}
  - {name: "overshoot [%]", kind: overshoot, signal: "plant.encoders[0]", from: 1.0, target: 3}
  - {name: "belief settling 2% [s]", kind: settling_time, signal: "bottom.mu_x[0]", from: 1.0, target: 3}
  - {name: "error at 3 s [rad/s]", kind: mean_error, signal: "plant.encoders[0]", target: 3, window: [2.5, 3.0]}
  - {name: "PWM peak", kind: peak, signal: "bottom.action[0]", window: [1.0, 3.0]}
  - {name: "F peak", kind: peak, signal: "bottom.free_energy[0]", window: [0.9, 3.0]}
  - {name: "stable", kind: stable, signal: "plant.truth[3]", bound: 10}   # |w_L| < 10 rad/s: no runaway or bang-bang cycle
