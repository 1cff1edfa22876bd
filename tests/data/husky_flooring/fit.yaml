# aidrive fit: a Husky A200 on indoor flooring (BorealTC, PROVENANCE.md), the skid-steer
# turn and the IMU's lag. Fitted on run 08 (22.8 s of curves), held out: run 01 (20 s).
# The measured wheel speeds drive the plant (linear between the 6.5 Hz rows), the
# simulated gyro is compared with the recorded yaw rate (100 Hz) at 50 Hz.
fit: husky-flooring
diagram: husky.yaml
recordings:
  - {name: run-08, file: flooring_08.csv, delay: {start: 0, bounds: [-0.3, 0.3]}}
  - {name: run-01, file: flooring_01.csv, validation: true}
inputs:
  - {block: cmd, columns: [velL, velR]}
compare:
  - {signal: "plant.imu[0]", column: wz}
parameters:
  - {name: "plant.mu_kinetic[1]", bounds: [0.1, 1.5]}
