# The thesis' ground finding revisited (issue 18, docs/RESULTS.md "The ground with the
# friction terms"): on the real floor the hierarchical controller's inner wheel
# "oscillates greatly" in the circle while the non-hierarchical one turns smoothly;
# the shipped plant gives only 1.2 x the yaw-rate fluctuation. Both controllers circle
# (v = 0.2 m/s, omega = 0.4 rad/s, the diagrams' default) on the ground, sensor noise as
# on the robot, on floors with the plant's friction terms switched on one at a time and
# all together, within the plausible ranges docs/RESULTS.md gives. Then the same without
# sensor noise (a limit cycle stays, a noise response goes), the pivot on the
# roughest floor, and a slower circle whose inner wheel nearly stops.
#   aidrive study diagrams/experiments/ground_friction.yaml -j2
study: ground_friction
title: "The ground finding with the friction terms"
report: docs/results/ground_friction.md
csv: docs/results/ground_friction.csv
figures: docs/figures
logs: runs/ground_friction
run_figures: false
defaults:
  diagram: diagrams/hierarchical.yaml
runs:
  - {name: nh-circle-shipped, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: []}
  - {name: h-circle-shipped, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: []}
  - {name: nh-circle-vs-0.005, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: [plant.stribeck_velocity=0.005]}
  - {name: h-circle-vs-0.005, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: [plant.stribeck_velocity=0.005]}
  - {name: nh-circle-vs-0.002, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: [plant.stribeck_velocity=0.002]}
  - {name: h-circle-vs-0.002, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: [plant.stribeck_velocity=0.002]}
  - {name: nh-circle-static-2.0, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: ['plant.mu_static=[1.0,1.01]']}
  - {name: h-circle-static-2.0, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: ['plant.mu_static=[1.0,1.01]']}
  - {name: nh-circle-static-2.0-vs-0.002, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: ['plant.mu_static=[1.0,1.01]', plant.stribeck_velocity=0.002]}
  - {name: h-circle-static-2.0-vs-0.002, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: ['plant.mu_static=[1.0,1.01]', plant.stribeck_velocity=0.002]}
  - {name: nh-circle-gear-peak, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: [plant.drivetrain_stribeck_peak=0.4, plant.drivetrain_stribeck_speed=0.1]}
  - {name: h-circle-gear-peak, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: [plant.drivetrain_stribeck_peak=0.4, plant.drivetrain_stribeck_speed=0.1]}
  - {name: nh-circle-load-transfer, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: [plant.com_height=0.12, plant.front_load_fraction=0.6]}
  - {name: h-circle-load-transfer, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: [plant.com_height=0.12, plant.front_load_fraction=0.6]}
  - {name: nh-circle-com-0.12, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: [plant.com_height=0.12]}
  - {name: h-circle-com-0.12, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: [plant.com_height=0.12]}
  - {name: nh-circle-front-0.6, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: [plant.front_load_fraction=0.6]}
  - {name: h-circle-front-0.6, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: [plant.front_load_fraction=0.6]}
  - {name: nh-circle-rough, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: ['plant.mu_static=[1.0,1.01]', plant.stribeck_velocity=0.002, plant.drivetrain_stribeck_peak=0.4, plant.drivetrain_stribeck_speed=0.1, plant.com_height=0.12, plant.front_load_fraction=0.6], figure: true}
  - {name: h-circle-rough, group: "circle on the ground, sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: ['plant.mu_static=[1.0,1.01]', plant.stribeck_velocity=0.002, plant.drivetrain_stribeck_peak=0.4, plant.drivetrain_stribeck_speed=0.1, plant.com_height=0.12, plant.front_load_fraction=0.6], figure: true}
  - {name: nh-circle-shipped-noise-free, group: "the same without sensor noise", diagram: diagrams/nonhierarchical.yaml, set: [plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-circle-shipped-noise-free, group: "the same without sensor noise", diagram: diagrams/hierarchical.yaml, set: [plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: nh-circle-vs-0.005-noise-free, group: "the same without sensor noise", diagram: diagrams/nonhierarchical.yaml, set: [plant.stribeck_velocity=0.005, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-circle-vs-0.005-noise-free, group: "the same without sensor noise", diagram: diagrams/hierarchical.yaml, set: [plant.stribeck_velocity=0.005, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: nh-circle-vs-0.002-noise-free, group: "the same without sensor noise", diagram: diagrams/nonhierarchical.yaml, set: [plant.stribeck_velocity=0.002, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-circle-vs-0.002-noise-free, group: "the same without sensor noise", diagram: diagrams/hierarchical.yaml, set: [plant.stribeck_velocity=0.002, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: nh-circle-static-2.0-noise-free, group: "the same without sensor noise", diagram: diagrams/nonhierarchical.yaml, set: ['plant.mu_static=[1.0,1.01]', plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-circle-static-2.0-noise-free, group: "the same without sensor noise", diagram: diagrams/hierarchical.yaml, set: ['plant.mu_static=[1.0,1.01]', plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: nh-circle-static-2.0-vs-0.002-noise-free, group: "the same without sensor noise", diagram: diagrams/nonhierarchical.yaml, set: ['plant.mu_static=[1.0,1.01]', plant.stribeck_velocity=0.002, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-circle-static-2.0-vs-0.002-noise-free, group: "the same without sensor noise", diagram: diagrams/hierarchical.yaml, set: ['plant.mu_static=[1.0,1.01]', plant.stribeck_velocity=0.002, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: nh-circle-gear-peak-noise-free, group: "the same without sensor noise", diagram: diagrams/nonhierarchical.yaml, set: [plant.drivetrain_stribeck_peak=0.4, plant.drivetrain_stribeck_speed=0.1, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-circle-gear-peak-noise-free, group: "the same without sensor noise", diagram: diagrams/hierarchical.yaml, set: [plant.drivetrain_stribeck_peak=0.4, plant.drivetrain_stribeck_speed=0.1, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: nh-circle-load-transfer-noise-free, group: "the same without sensor noise", diagram: diagrams/nonhierarchical.yaml, set: [plant.com_height=0.12, plant.front_load_fraction=0.6, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-circle-load-transfer-noise-free, group: "the same without sensor noise", diagram: diagrams/hierarchical.yaml, set: [plant.com_height=0.12, plant.front_load_fraction=0.6, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: nh-circle-com-0.12-noise-free, group: "the same without sensor noise", diagram: diagrams/nonhierarchical.yaml, set: [plant.com_height=0.12, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-circle-com-0.12-noise-free, group: "the same without sensor noise", diagram: diagrams/hierarchical.yaml, set: [plant.com_height=0.12, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: nh-circle-front-0.6-noise-free, group: "the same without sensor noise", diagram: diagrams/nonhierarchical.yaml, set: [plant.front_load_fraction=0.6, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-circle-front-0.6-noise-free, group: "the same without sensor noise", diagram: diagrams/hierarchical.yaml, set: [plant.front_load_fraction=0.6, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: nh-circle-rough-noise-free, group: "the same without sensor noise", diagram: diagrams/nonhierarchical.yaml, set: ['plant.mu_static=[1.0,1.01]', plant.stribeck_velocity=0.002, plant.drivetrain_stribeck_peak=0.4, plant.drivetrain_stribeck_speed=0.1, plant.com_height=0.12, plant.front_load_fraction=0.6, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: h-circle-rough-noise-free, group: "the same without sensor noise", diagram: diagrams/hierarchical.yaml, set: ['plant.mu_static=[1.0,1.01]', plant.stribeck_velocity=0.002, plant.drivetrain_stribeck_peak=0.4, plant.drivetrain_stribeck_speed=0.1, plant.com_height=0.12, plant.front_load_fraction=0.6, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0]}
  - {name: nh-pivot-rough, group: "pivot on the roughest floor, sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: ['cmd.after=[0,0,0.4]', 'plant.mu_static=[1.0,1.01]', plant.stribeck_velocity=0.002, plant.drivetrain_stribeck_peak=0.4, plant.drivetrain_stribeck_speed=0.1, plant.com_height=0.12, plant.front_load_fraction=0.6]}
  - {name: h-pivot-rough, group: "pivot on the roughest floor, sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: ['cmd.after=[0,0,0.4]', 'plant.mu_static=[1.0,1.01]', plant.stribeck_velocity=0.002, plant.drivetrain_stribeck_peak=0.4, plant.drivetrain_stribeck_speed=0.1, plant.com_height=0.12, plant.front_load_fraction=0.6]}
  - {name: nh-slow-circle-shipped, group: "a slower circle, v = 0.11 m/s: the inner wheel near rest, sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: ['cmd.after=[0.11,0,0.4]']}
  - {name: h-slow-circle-shipped, group: "a slower circle, v = 0.11 m/s: the inner wheel near rest, sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: ['cmd.after=[0.11,0,0.4]']}
  - {name: nh-slow-circle-static-2.0-vs-0.002, group: "a slower circle, v = 0.11 m/s: the inner wheel near rest, sensor noise as on the robot", diagram: diagrams/nonhierarchical.yaml, set: ['cmd.after=[0.11,0,0.4]', 'plant.mu_static=[1.0,1.01]', plant.stribeck_velocity=0.002]}
  - {name: h-slow-circle-static-2.0-vs-0.002, group: "a slower circle, v = 0.11 m/s: the inner wheel near rest, sensor noise as on the robot", diagram: diagrams/hierarchical.yaml, set: ['cmd.after=[0.11,0,0.4]', 'plant.mu_static=[1.0,1.01]', plant.stribeck_velocity=0.002]}
metrics:
  - {name: "yaw-rate RMS [rad/s]", kind: rms, signal: "plant.truth[2]", window: [3, 6]}
  - {name: "w_L RMS [rad/s]", kind: rms, signal: "plant.truth[3]", window: [3, 6]}
  - {name: "w_R RMS [rad/s]", kind: rms, signal: "plant.truth[4]", window: [3, 6]}
  - {name: "omega error [rad/s]", kind: mean_error, signal: "plant.truth[2]", target: "cmd.out[2]", window: [4, 6]}
  - {name: "w_L mean [rad/s]", kind: mean, signal: "plant.truth[3]", window: [4, 6]}
  - {name: "stable", kind: stable, bound: 1.0e6}
