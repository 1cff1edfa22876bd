# aidrive fit: a Husky A200 on indoor flooring (BorealTC, PROVENANCE.md): the floor's
# lateral friction (static = kinetic: with a static peak the simulated robot sticks and
# slips through these curves where the real one turns smoothly, docs/fitting.md) and the
# IMU's lag. Fitted on the first 12 s of run 08, held out: the first 12 s of run 01.
# The measured wheel speeds drive the plant (linear between the 6.5 Hz rows); the
# simulated gyro is compared with the recorded yaw rate (100 Hz) at 50 Hz from 2.5 s,
# after the spin-up from rest that the recordings (already moving at t = 0) do not have.
fit: husky-flooring
diagram: husky.yaml
recordings:
  - {name: run-08, file: flooring_08.csv, duration: 12, delay: {start: 0, bounds: [-0.3, 0.3]}}
  - {name: run-01, file: flooring_01.csv, duration: 12, validation: true}
inputs:
  - {block: cmd, columns: [velL, velR]}
compare:
  - {signal: "plant.imu[0]", column: wz, window: [2.5, 12]}
parameters:
  - {name: params.mu_lateral, bounds: [0.1, 1.5]}
