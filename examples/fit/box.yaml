# The Jackal on the box (wheels free) driven by PWM: the plant that
# examples/fit_box.yaml fits to the recordings beside this file. `cmd` is
# replaced by the recorded commands in the fit; run on its own, it drives the
# steps that made the recordings:
#   aidrive run examples/fit/box.yaml --set plant.drivetrain_coulomb=0.55 \
#       --set plant.drivetrain_viscous=0.03 --set plant.seed=7 --out runs/box-steps
diagram: fit_box
time: {duration: 3, solver: cvode-bdf, rtol: 1.0e-8, atol: 1.0e-10}
blocks:
  cmd: {type: samples, hold: true, times: [0, 0.2, 1.0, 2.0],
        values: [[0, 0], [0.15, 0.3], [0.45, -0.2], [-0.3, 0.1]]}
  plant: {type: jackal_sim, include: ../../diagrams/plants/jackal.yaml, mode: pwm, on_box: true}
wires:
  - cmd.out -> plant.command
log: {rate: 20, signals: [cmd.out, plant.encoders]}
plot:
  - {title: "PWM duty", signals: [cmd.out]}
  - {title: "encoders (rad/s)", signals: [plant.encoders]}
