# aidrive fit examples/fit_box.yaml: the gearbox friction of the Jackal's drivetrain
# from PWM steps on the box (docs/fitting.md). The recordings were made with
# examples/fit/box.yaml at drivetrain_coulomb 0.55 N m and drivetrain_viscous
# 0.03 N m s/rad (shipped: 0.4, 0.02) with 0.02 rad/s encoder noise; the fit starts
# from the shipped values. On the box the floor's friction does nothing: the fit
# reports mu_kinetic as not identified.
fit: box-friction
diagram: fit/box.yaml
recordings:
  - {name: steps, file: fit/box_steps.csv}
  - {name: held-out, file: fit/box_held.csv, validation: true}
inputs:
  - {block: cmd, columns: ["cmd.out[0]", "cmd.out[1]"], hold: true}
compare:
  - {signal: "plant.encoders[0]", column: "plant.encoders[0]"}
  - {signal: "plant.encoders[1]", column: "plant.encoders[1]"}
parameters:
  - {name: plant.drivetrain_viscous, bounds: [0, 0.2]}
  - {name: plant.drivetrain_coulomb, bounds: [0, 2]}
  - {name: "plant.mu_kinetic[0]", bounds: [0.3, 0.7]}
