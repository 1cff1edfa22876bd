# Tuning of the non-hierarchical controller (thesis ch. 6.1.2) on the box, circle command
# (v = 0.2 m/s, omega = 0.4 rad/s at t = 1 s): first the beliefs (kappa_x, tau), then the
# actions (kappa_a), each swept around the tuned point of diagrams/nonhierarchical.yaml,
# without sensor noise (the responses and 2 % settling times of the loop itself).
#   aidrive study diagrams/tuning/nonhierarchical_study.yaml -j1
study: tuning_nonhierarchical
title: "Non-hierarchical controller tuning (thesis ch. 6.1.2)"
intro: docs/results_intro_tuning_nonhierarchical.md
figures: docs/figures
report: docs/results/tuning_nonhierarchical.md
logs: runs/tuning_nonhierarchical
run_figures: false
defaults:
  diagram: diagrams/nonhierarchical.yaml
  set: [plant.on_box=true, time.duration=3, plant.encoder_noise=0, plant.gyro_noise=0,
        plant.accel_noise=0, log.rate=250]
runs:
  - {name: tau-0.5,  group: "beliefs: tau (step 1)", set: [aic.tau=0.5]}
  - {name: tau-0.2,  group: "beliefs: tau (step 1)", set: [aic.tau=0.2]}
  - {name: tau-0.1,  group: "beliefs: tau (step 1)", set: [aic.tau=0.1]}
  - {name: kappa_x-0.05, group: "beliefs: kappa_x (step 1)", set: [aic.kappa_x=0.05]}
  - {name: kappa_x-0.1,  group: "beliefs: kappa_x (step 1)", set: [aic.kappa_x=0.1]}
  - {name: kappa_x-0.5,  group: "beliefs: kappa_x (step 1)", set: [aic.kappa_x=0.5]}
  - {name: kappa_a-20,  group: "actions: kappa_a (step 2)", set: [aic.kappa_a=20]}
  - {name: kappa_a-40,  group: "actions: kappa_a (step 2)", set: [aic.kappa_a=40]}
  - {name: kappa_a-80,  group: "actions: kappa_a (step 2)", set: [aic.kappa_a=80]}
  - {name: kappa_a-120, group: "actions: kappa_a (step 2)", set: [aic.kappa_a=120]}
  - {name: kappa_a-200, group: "actions: kappa_a (step 2)", set: [aic.kappa_a=200]}
  - {name: kappa_a-400, group: "actions: kappa_a (step 2)", set: [aic.kappa_a=400]}
compare:
  - {title: "right encoder w_R (rad/s)", signals: ["plant.encoders[1]"], range: [-0.5, 4.5]}
  - {title: "left encoder w_L (rad/s)", signals: ["plant.encoders[0]"], range: [-0.5, 2]}
  - {title: "belief omega (rad/s)", signals: ["aic.mu_x[2]"], range: [0, 0.5]}
  - {title: "right wheel command (rad/s)", signals: ["aic.action[1]"], range: [-0.5, 4.5]}
metrics:
  - {name: "rise w_R [s]", kind: rise_time, signal: "plant.encoders[1]", from: 1.0}
  - {name: "settling w_L 2% [s]", kind: settling_time, signal: "plant.encoders[0]", from: 1.0}
  - {name: "settling w_R 2% [s]", kind: settling_time, signal: "plant.encoders[1]", from: 1.0}
  - {name: "overshoot w_R [%]", kind: overshoot, signal: "plant.encoders[1]", from: 1.0}
  - {name: "belief omega settling [s]", kind: settling_time, signal: "aic.mu_x[2]", from: 1.0, target: 0.4}
  - {name: "F peak", kind: peak, signal: "aic.free_energy[0]", window: [0.9, 3.0]}
  - {name: "stable", kind: stable, bound: 1.0e6}
