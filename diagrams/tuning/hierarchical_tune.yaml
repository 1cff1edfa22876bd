# `aidrive tune` of the thesis' hierarchical controller (diagrams/hierarchical.yaml),
# bottom-up as the thesis tunes it (ch. 6.1.3, docs/tuning.md), against the hand
# tuning shipped in the diagram (the start values). docs/tuning-auto.md.
#
# The specification, written down before tuning:
#   - objective: the integral of the absolute error (IAE, rad/s s) of both wheel
#     speeds (encoders) against the speeds the kinematics ask for, from the step at
#     1 s to 3 s, summed over the circle (v = 0.2 m/s, omega = 0.4 rad/s) and the
#     pivot (omega = 0.4 rad/s), on the box and on the ground;
#   - constraints, on the box (where the thesis tuned): both wheels settle (2 %)
#     within 0.5 s with at most 5 % overshoot; everywhere: every run completes and
#     the wheel speeds stay below 20 rad/s (`stable`);
#   - noise off (a 2 % band is the size of the encoder noise, docs/tuning.md), the
#     fast solver (rosenbrock2 at 0.5 ms), 3 s runs.
#   - stable with a margin: on the circle on the box, the largest growth rate once the
#     plant's pose and wheel angles (integrators nothing reads) are left out
#     (growth_rate_without_neutral, docs/stability.md) is at most -1 1/s: every mode
#     of the loop decays at least e-fold per second (the hand tuning: -11.8 1/s). One
#     scenario only: the analysis at the end of the run costs about 1.5 runs more per
#     evaluation, and the slow modes it guards against are the controller's (the top
#     layer's beliefs), the same on the four scenarios. The validation reports the
#     margin on all four.
#   The validation also re-runs the thesis' experiments of this controller
#   (diagrams/experiments/thesis_experiments.yaml) with the start and the tuned values.
#
#   aidrive tune diagrams/tuning/hierarchical_tune.yaml -j2
#
# Wheel speeds asked for (r = 0.098 m, b = 0.5621 m): circle w_L = (0.2 - 0.4 b/2)/r
# = 0.8937, w_R = (0.2 + 0.4 b/2)/r = 3.1880; pivot -/+ 0.4 (b/2)/r = -/+ 1.1471 rad/s.
tune: auto_tuning
title: "Automatic tuning of the hierarchical controller (aidrive tune)"
out: runs/tune/auto_tuning
report: docs/results/auto_tuning.md
figures: docs/figures
intro: docs/results_intro_auto_tuning.md
seed: 1
optimiser: {global: crs2, local: bobyqa, global_share: 0.8}
penalty: {weight: 100, failed: 1.0e6}
defaults:
  diagram: diagrams/hierarchical.yaml
  set: [time.solver=rosenbrock2, time.step=0.0005, time.duration=3, log.rate=100]
parameters:
  - {path: bottom.kappa_a, min: 0.01, max: 1, scale: log}
  - {path: bottom.kappa_x, min: 0.05, max: 20, scale: log}
  - {path: "bottom.sigma_y[0]", min: 0.01, max: 10, scale: log}
  - {path: top.kappa_x, min: 0.01, max: 1, scale: log}
  - {path: top.sigma_x, min: 0.002, max: 1, scale: log}
  - {path: top.kappa_v, min: 1, max: 200, scale: log}
  - {path: top.c, min: 0.005, max: 1, scale: log}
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
  # 1. The bottom layer: its action and belief rates and the encoder variance, on the box.
  - name: bottom layer
    parameters: [bottom.kappa_a, bottom.kappa_x, "bottom.sigma_y[0]"]
    scenarios: [circle-box, pivot-box]
    objective:
      - {metric: "IAE w_L circle", scenarios: [circle-box]}
      - {metric: "IAE w_R circle", scenarios: [circle-box]}
      - {metric: "IAE w_L pivot", scenarios: [pivot-box]}
      - {metric: "IAE w_R pivot", scenarios: [pivot-box]}
    budget: {evaluations: 500}
  # 2. The top layer's beliefs: rate and prior variance, on the box and the ground.
  - name: top layer
    parameters: [top.kappa_x, top.sigma_x]
    budget: {evaluations: 350}
  # 3. The causal states: kappa_v and the coefficient c on the message from below.
  - name: causal states
    parameters: [top.kappa_v, top.c]
    budget: {evaluations: 350}
experiments:
  study: diagrams/experiments/thesis_experiments.yaml
  runs: [h-1-pivot-box, h-2-circle-box, h-3-pivot-ground, h-4-circle-ground,
         h-1-pivot-box-noise-free, h-2-circle-box-noise-free, h-3-pivot-ground-noise-free,
         h-4-circle-ground-noise-free]
compare:
  - {title: "left wheel, encoder (rad/s)", signals: ["plant.encoders[0]"]}
  - {title: "right wheel, encoder (rad/s)", signals: ["plant.encoders[1]"]}
  - {title: "causal states mu_v (rad/s)", signals: ["top.mu_v[0]", "top.mu_v[1]"]}
  - {title: "PWM", signals: ["bottom.action"]}
