# The hierarchical controller's bottom layer on its own, the first step of the thesis'
# bottom-up tuning (ch. 6.1.3 step 1, ch. 6.2.1): beliefs about the wheel speeds,
# observations = the 20 Hz encoders, actions = PWM, and a manual prior eta instead of
# the top layer's causal states. The robot is on the box (wheels suspended), as the
# thesis tuned it. The prior steps 0 -> 3 rad/s at t = 1 s (fig. 6.1-6.4), then
# 3 -> 5 at t = 4 s and back to 3 at t = 7 s (fig. 6.5); the sweeps run only the first
# step (time.duration=3). The layer's parameters are those of diagrams/hierarchical.yaml.
#
#   aidrive run diagrams/tuning/bottom_layer.yaml
#   aidrive run diagrams/tuning/bottom_layer.yaml --set bottom.kappa_a=0.4 --set time.duration=3
#   aidrive run diagrams/tuning/bottom_layer.yaml --set bottom.rate=20          # fig. 6.4
diagram: bottom_layer
params:
  encoder_rate: 20
time:
  duration: 10.0
  solver: cvode-bdf
  rtol: 1.0e-6
  atol: 1.0e-8
blocks:
  step1: {type: step, time: 1.0, before: [0, 0], after: [3, 3]}
  step2: {type: step, time: 4.0, before: [0, 0], after: [2, 2]}
  step3: {type: step, time: 7.0, before: [0, 0], after: [-2, -2]}
  prior: {type: sum, signs: "+++"}                 # eta: 0 -> 3 -> 5 -> 3 rad/s
  bottom:
    type: layer
    include: loop_500hz.yaml   # rate: 500 (Euler); --set bottom.rate=20 changes it (fig. 6.4),
                               # --set bottom.include=loop_continuous.yaml makes the layer continuous
    n_x: 2
    order: 3
    tau: 0.1
    kappa_x: 0.5
    sigma_x: 1
    n_y: 2
    sigma_y: [0.1, 1.0e4, 1.0e8, 1.0e12]
    n_a: 2
    kappa_a: 0.1
    a_min: -1
    a_max: 1
  gen_enc: {type: generalizer, order: 3, rate: $encoder_rate}
  plant: {type: jackal_sim, include: ../plants/jackal.yaml, mode: pwm, on_box: true,
          encoder_rate: $encoder_rate}
wires:
  - step1.out -> prior.in1
  - step2.out -> prior.in2
  - step3.out -> prior.in3
  - prior.out -> bottom.prior
  - plant.encoders -> gen_enc.in
  - gen_enc.out -> bottom.y
  - bottom.action -> plant.command
log:
  rate: 500
  signals: [prior.out, plant.encoders, plant.truth, bottom.mu_x, bottom.action, bottom.free_energy]
plot:   # the panels of the thesis' fig. 6.5
  - {title: "left wheel (rad/s): prior, encoder, belief", signals: ["prior.out[0]", "plant.encoders[0]", "bottom.mu_x[0]"]}
  - {title: "right wheel (rad/s): prior, encoder, belief", signals: ["prior.out[1]", "plant.encoders[1]", "bottom.mu_x[1]"]}
  - {title: "motor commands (PWM)", signals: [bottom.action]}
  - {title: "free energy", signals: [bottom.free_energy]}
