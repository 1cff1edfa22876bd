# `aidrive tune` on the toy (docs/tuning-auto.md): the action rate kappa_a and the
# belief rate kappa_x of one layer on a first-order motor, to the least integral of
# the absolute tracking error (IAE) after the step, with at most 5 % overshoot.
#
#   aidrive tune examples/tune/first_order_tune.yaml       # about 50 evaluations, seconds
tune: first_order
title: "Toy: one layer on a first-order motor"
out: runs/tune/first_order
seed: 1
optimiser: {global: crs2, local: bobyqa, global_share: 0.5}
parameters:
  - {path: layer.kappa_a, min: 1.0e-4, max: 0.1, scale: log}   # start: the diagram's 0.003
  - {path: layer.kappa_x, min: 0.05, max: 2, scale: log}
scenarios:
  - {name: step, diagram: examples/tune/first_order.yaml}
metrics:
  - {name: iae, kind: iae, signal: "motor.out[0]", target: "cmd.out[0]", from: 0.2}
  - {name: overshoot, kind: overshoot, signal: "motor.out[0]", target: "1", from: 0.2}
  - {name: settling, kind: settling_time, signal: "motor.out[0]", target: "1", from: 0.2}
objective:
  - {metric: iae}
constraints:
  - {metric: overshoot, max: 5}
budget: {evaluations: 50}
compare:
  - {title: "speed (rad/s)", signals: ["motor.out[0]", "cmd.out[0]"]}
