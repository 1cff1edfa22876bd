# `aidrive tune` of the thesis' non-hierarchical controller (diagrams/nonhierarchical.yaml)
# in the thesis' order (ch. 6.1.2, docs/tuning.md): the beliefs first, then the actions,
# against the hand tuning shipped in the diagram (the start values). The same
# scenarios, metrics, objective and constraints as diagrams/tuning/hierarchical_tune.yaml,
# so that the two reports compare. docs/tuning-auto.md.
#
# The specification, written down before tuning (that of the hierarchical tune):
#   - objective: the IAE (rad/s s) of both wheel speeds (encoders) against the speeds
#     the kinematics ask for, from the step at 1 s to 3 s, summed over the circle
#     (v = 0.2 m/s, omega = 0.4 rad/s) and the pivot (omega = 0.4 rad/s), on the box
#     and on the ground;
#   - constraints, on the box: both wheels settle (2 %) within 0.5 s with at most 5 %
#     overshoot; everywhere: every run completes with the wheel speeds below 20 rad/s;
#   - noise off, the fast solver (rosenbrock2 at 0.5 ms), 3 s runs.
#   - stable with a margin: on the circle on the box, the largest growth rate once the
#     plant's pose and wheel angles are left out (growth_rate_without_neutral,
#     docs/stability.md) is at most -1 1/s (the hand tuning: -14.5 1/s); one scenario
#     only, as in the hierarchical tune (about 1.5 runs more per evaluation). The
#     validation reports the margin on all four.
#
#   aidrive tune diagrams/tuning/nonhierarchical_tune.yaml -j2
#
# Wheel speeds asked for (r = 0.098 m, b = 0.5621 m): circle w_L = 0.8937, w_R = 3.1880;
# pivot -/+ 1.1471 rad/s.
tune: auto_tuning_nonhierarchical
title: "Automatic tuning of the non-hierarchical controller (aidrive tune)"
out: runs/tune/auto_tuning_nonhierarchical
report: docs/results/auto_tuning_nonhierarchical.md
figures: docs/figures
intro: docs/results_intro_auto_tuning_nonhierarchical.md
seed: 1
optimiser: {global: crs2, local: bobyqa, global_share: 0.8}
penalty: {weight: 100, failed: 1.0e6}
defaults:
  diagram: diagrams/nonhierarchical.yaml
  set: [time.solver=rosenbrock2, time.step=0.0005, time.duration=3, log.rate=100]
parameters:
  - {path: aic.kappa_x, min: 0.05, max: 5, scale: log}
  - {path: aic.tau, min: 0.02, max: 0.5, scale: log}
  - {path: aic.sigma_x, min: 0.01, max: 100, scale: log}
  - {path: aic.kappa_a, min: 10, max: 1000, scale: log}
scenarios:
  - {name: circle-box, set: [plant.on_box=true], noise: false}
  - {name: pivot-box, set: [plant.on_box=true, "cmd.after=[0,0,0.4]"], noise: false}
  - {name: circle-ground, noise: false}
  - {name: pivot-ground, set: ["cmd.after=[0,0,0.4]"], noise: false}
metrics:
  - {name: "IAE w_L circle", kind: iae, signal: "plant.encoders[0]", target: "0.8937", from: 1.0}
  - {name: "IAE w_R circle", kind: iae, signal: "plant.encoders[1]", target: "3.1880", from: 1.0}
  - {name: "IAE w_L pivot", kind: iae, signal: "plant.encoders[0]", target: "-1.1471", from: 1.0}
  - {name: "IAE w_R pivot", kind: iae, signal: "plant.encoders[1]", target: "1.1471", from: 1.0}
  - {name: "w_L settling 2% [s]", kind: settling_time, signal: "plant.encoders[0]", from: 1.0}
  - {name: "w_R settling 2% [s]", kind: settling_time, signal: "plant.encoders[1]", from: 1.0}
  - {name: "w_L overshoot [%]", kind: overshoot, signal: "plant.encoders[0]", from: 1.0}
  - {name: "w_R overshoot [%]", kind: overshoot, signal: "plant.encoders[1]", from: 1.0}
  - {name: "stable", kind: stable, signal: "plant.encoders[1]", bound: 20}
  - {name: "margin [1/s]", kind: growth_rate_without_neutral}
objective:
  - {metric: "IAE w_L circle", scenarios: [circle-box, circle-ground]}
  - {metric: "IAE w_R circle", scenarios: [circle-box, circle-ground]}
  - {metric: "IAE w_L pivot", scenarios: [pivot-box, pivot-ground]}
  - {metric: "IAE w_R pivot", scenarios: [pivot-box, pivot-ground]}
constraints:
  - {metric: "w_L settling 2% [s]", max: 0.5, scenarios: [circle-box, pivot-box]}
  - {metric: "w_R settling 2% [s]", max: 0.5, scenarios: [circle-box, pivot-box]}
  - {metric: "w_L overshoot [%]", max: 5, scenarios: [circle-box, pivot-box]}
  - {metric: "w_R overshoot [%]", max: 5, scenarios: [circle-box, pivot-box]}
  - {metric: stable, min: 1}
  - {metric: "margin [1/s]", max: -1, scenarios: [circle-box]}
stages:
  # 1. The beliefs: their rate, the generalized time constant and the prior's variance.
  - name: beliefs
    parameters: [aic.kappa_x, aic.tau, aic.sigma_x]
    budget: {evaluations: 400}
  # 2. The actions: the rate of the wheel-speed commands to the MCU PID.
  - name: actions
    parameters: [aic.kappa_a]
    budget: {evaluations: 100}
experiments:
  study: diagrams/experiments/thesis_experiments.yaml
  runs: [nh-1-pivot-box, nh-2-circle-box, nh-3-pivot-ground, nh-4-circle-ground,
         nh-1-pivot-box-noise-free, nh-2-circle-box-noise-free, nh-3-pivot-ground-noise-free,
         nh-4-circle-ground-noise-free]
compare:
  - {title: "left wheel, encoder (rad/s)", signals: ["plant.encoders[0]"]}
  - {title: "right wheel, encoder (rad/s)", signals: ["plant.encoders[1]"]}
  - {title: "belief omega (rad/s)", signals: ["aic.mu_x[2]"]}
  - {title: "wheel-speed commands (rad/s)", signals: ["aic.action"]}
