# The smallest useful diagram: a damped oscillator driven by a step, logged
# and plotted. Run it with
#   aidrive run examples/damped_oscillator.yaml
# and try an override:
#   aidrive run examples/damped_oscillator.yaml --set force.after=2 --set time.duration=20
diagram: damped_oscillator
params:
  omega2: 4.0          # stiffness / mass [1/s^2]
  damping: 0.4         # damping / mass [1/s]
time:
  duration: 10.0
  solver: cvode-bdf
  rtol: 1.0e-8
  atol: 1.0e-10
blocks:
  force: {type: step, time: 1.0, before: 0, after: 1}
  plant:
    type: state_space
    A: [[0, 1], [-$omega2, -$damping]]
    B: [[0], [1]]
    C: [[1, 0], [0, 1]]
    initial: [0, 0]
  sampled: {type: zoh, rate: 20}
wires:
  - force.out -> plant.in
  - plant.out -> sampled.in
log:
  rate: 100
  signals: [force.out, plant.out, sampled.out]
plot:
  - {title: "input force", signals: [force.out]}
  - {title: "position and velocity (continuous and sampled at 20 Hz)", signals: [plant.out, sampled.out]}
