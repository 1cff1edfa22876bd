# A study: the same diagram under several overrides, compared in one table.
#   aidrive study examples/oscillator_study.yaml
# writes runs/oscillator_study/<run>/log.csv, runs/oscillator_study/figures/<run>.png,
# runs/oscillator_study/RESULTS.md and RESULTS.csv.
study: oscillator_study
title: "Damped oscillator: how damping shapes the step response"
defaults:
  diagram: examples/damped_oscillator.yaml
  set: [time.duration=20]
runs:
  - {name: damping-0.4, set: [params.damping=0.4], group: underdamped}
  - {name: damping-1.0, set: [params.damping=1.0], group: underdamped}
  - {name: damping-4.0, set: [params.damping=4.0], group: critically damped}
metrics:
  - {name: "rise [s]", kind: rise_time, signal: "plant.out[0]", from: 1.0}
  - {name: "settling 2% [s]", kind: settling_time, signal: "plant.out[0]", from: 1.0}
  - {name: "overshoot [%]", kind: overshoot, signal: "plant.out[0]", from: 1.0}
  - {name: "final", kind: mean, signal: "plant.out[0]", window: [18, 20]}
  - {name: "stable", kind: stable}
