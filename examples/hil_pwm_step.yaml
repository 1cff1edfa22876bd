# Hardware-in-the-loop example: an open-loop PWM step (Drive MODE_PWM, the mode of
# the thesis' hierarchical controller), 0 -> [0.3, 0.3] at t = 1 s, back to 0 at 6 s.
#   simulated:   aidrive run examples/hil_pwm_step.yaml
#   on ROS:      aidrive run examples/hil_pwm_step.yaml --set plant.type=jackal_ros
#                (jackal_sim_node must then run with --mode pwm; docs/hardware.md)
diagram: hil-pwm-step
time:
  duration: 8.0
  solver: cvode-bdf
blocks:
  up:    {type: step, time: 1.0, before: [0, 0], after: [0.3, 0.3]}
  down:  {type: step, time: 6.0, before: [0, 0], after: [-0.3, -0.3]}
  cmd:   {type: sum, signs: "++"}
  plant: {type: jackal_sim, include: ../diagrams/plants/jackal.yaml, mode: pwm, on_box: true}
wires:
  - up.out -> cmd.in1
  - down.out -> cmd.in2
  - cmd.out -> plant.command
log:
  rate: 100
  signals: [cmd.out, plant.encoders, plant.imu]
