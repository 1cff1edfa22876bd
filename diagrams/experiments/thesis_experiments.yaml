# The thesis' comparison (ch. 3.4, ch. 7, tables 3.1 / 7.1): both controllers, pivot
# (v = 0, omega = 0.4 rad/s) and circle (v = 0.2 m/s, omega = 0.4 rad/s), on the box
# (wheels suspended) and on the ground: 8 runs, each the diagram's default (circle on
# the ground, command step at t = 1 s) with overrides. The same 8 again without sensor
# noise for the step-response metrics (a 2 % band of a 0.9-1.2 rad/s wheel step is
# about the encoder noise, sigma 0.02 rad/s), and the hierarchical controller's circle
# on the ground with faster encoders (the thesis' explanation of its oscillation, ch. 7.3).
#   aidrive study diagrams/experiments/thesis_experiments.yaml -j1
study: thesis_experiments
title: "The thesis' 8 experiments"
intro: docs/results_intro.md
figures: docs/figures
report: docs/RESULTS.md
csv: docs/results/thesis_experiments.csv
logs: runs/thesis_experiments
defaults:
  diagram: diagrams/hierarchical.yaml
runs:
  - {name: nh-1-pivot-box, group: "the 8 experiments (tables 3.1 / 7.1), sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: ['cmd.after=[0,0,0.4]', plant.on_box=true]}
  - {name: nh-2-circle-box, group: "the 8 experiments (tables 3.1 / 7.1), sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: [plant.on_box=true]}
  - {name: nh-3-pivot-ground, group: "the 8 experiments (tables 3.1 / 7.1), sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: ['cmd.after=[0,0,0.4]']}
  - {name: nh-4-circle-ground, group: "the 8 experiments (tables 3.1 / 7.1), sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: []}
  - {name: h-1-pivot-box, group: "the 8 experiments (tables 3.1 / 7.1), sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: ['cmd.after=[0,0,0.4]', plant.on_box=true]}
  - {name: h-2-circle-box, group: "the 8 experiments (tables 3.1 / 7.1), sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: [plant.on_box=true]}
  - {name: h-3-pivot-ground, group: "the 8 experiments (tables 3.1 / 7.1), sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: ['cmd.after=[0,0,0.4]']}
  - {name: h-4-circle-ground, group: "the 8 experiments (tables 3.1 / 7.1), sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: []}
  - {name: nh-1-pivot-box-noise-free, group: "the same 8 without sensor noise: step-response metrics", diagram: diagrams/nonhierarchical.yaml, figure: false,
     set: ['cmd.after=[0,0,0.4]', plant.on_box=true, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: nh-2-circle-box-noise-free, group: "the same 8 without sensor noise: step-response metrics", diagram: diagrams/nonhierarchical.yaml, figure: false,
     set: [plant.on_box=true, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: nh-3-pivot-ground-noise-free, group: "the same 8 without sensor noise: step-response metrics", diagram: diagrams/nonhierarchical.yaml, figure: false,
     set: ['cmd.after=[0,0,0.4]', plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: nh-4-circle-ground-noise-free, group: "the same 8 without sensor noise: step-response metrics", diagram: diagrams/nonhierarchical.yaml, figure: false,
     set: [plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-1-pivot-box-noise-free, group: "the same 8 without sensor noise: step-response metrics", diagram: diagrams/hierarchical.yaml, figure: false,
     set: ['cmd.after=[0,0,0.4]', plant.on_box=true, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-2-circle-box-noise-free, group: "the same 8 without sensor noise: step-response metrics", diagram: diagrams/hierarchical.yaml, figure: false,
     set: [plant.on_box=true, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-3-pivot-ground-noise-free, group: "the same 8 without sensor noise: step-response metrics", diagram: diagrams/hierarchical.yaml, figure: false,
     set: ['cmd.after=[0,0,0.4]', plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-4-circle-ground-noise-free, group: "the same 8 without sensor noise: step-response metrics", diagram: diagrams/hierarchical.yaml, figure: false,
     set: [plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-4-circle-ground-encoders-50hz, group: "hierarchical, circle on the ground: encoder rate (ch. 7.3)", diagram: diagrams/hierarchical.yaml, figure: false,
     set: [params.encoder_rate=50]}
  - {name: h-4-circle-ground-encoders-100hz, group: "hierarchical, circle on the ground: encoder rate (ch. 7.3)", diagram: diagrams/hierarchical.yaml, figure: true,
     set: [params.encoder_rate=100]}
  - {name: h-4-circle-ground-encoders-200hz, group: "hierarchical, circle on the ground: encoder rate (ch. 7.3)", diagram: diagrams/hierarchical.yaml, figure: false,
     set: [params.encoder_rate=200]}
  - {name: nh-4-circle-ground-encoders-100hz, group: "hierarchical, circle on the ground: encoder rate (ch. 7.3)", diagram: diagrams/nonhierarchical.yaml, figure: false,
     set: [params.encoder_rate=100]}
metrics:
  - {name: "rise w_R [s]", kind: rise_time, signal: "plant.encoders[1]", from: 1.0}
  - {name: "settling w_L 2% [s]", kind: settling_time, signal: "plant.encoders[0]", from: 1.0}
  - {name: "settling w_R 2% [s]", kind: settling_time, signal: "plant.encoders[1]", from: 1.0}
  - {name: "overshoot w_R [%]", kind: overshoot, signal: "plant.encoders[1]", from: 1.0}
  - {name: "v_x error [m/s]", kind: mean_error, signal: "plant.truth[0]", target: "cmd.out[0]", window: [4, 6]}
  - {name: "omega error [rad/s]", kind: mean_error, signal: "plant.truth[2]", target: "cmd.out[2]", window: [4, 6]}
  - {name: "yaw-rate RMS [rad/s]", kind: rms, signal: "plant.truth[2]", window: [3, 6]}
  - {name: "w_L RMS [rad/s]", kind: rms, signal: "plant.truth[3]", window: [3, 6]}
  - {name: "omega belief [rad/s]", kind: mean, signal: ["top.mu_x[2]", "aic.mu_x[2]"], window: [4, 6]}
  - {name: "believed w_L [rad/s]", kind: mean, signal: ["top.mu_v[0]", "expected_wheels.out[0]"], window: [4, 6]}
  - {name: "believed w_R [rad/s]", kind: mean, signal: ["top.mu_v[1]", "expected_wheels.out[1]"], window: [4, 6]}
  - {name: "F peak", kind: peak, signal: ["top.free_energy[0]", "aic.free_energy[0]"], window: [0.9, 6]}
  - {name: "stable", kind: stable, bound: 1.0e6}
