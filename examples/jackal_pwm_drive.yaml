# The simulated Jackal driven open loop in PWM mode (control mode 3 of the
# thesis, ch. 3.1: "open loop voltage commands to the motor driver", the mode
# the hierarchical controller acts through). No controller: the command is a
# duty cycle per side, [left, right] in [-1, 1] of the battery voltage.
#
#   aidrive run examples/jackal_pwm_drive.yaml
#   aidrive run examples/jackal_pwm_drive.yaml --set plant.on_box=true    # wheels in the air
#   aidrive plot runs/jackal_pwm_drive/log.csv --signals plant.truth[5],plant.truth[6]
#
# Scenario: drive straight at 30 % duty, then turn left on an arc (right side
# faster), then release the command (duty 0: the motors brake through their
# back-EMF and the robot stops).
# What to look at: the trajectory x, y (truth[5], truth[6]); the wheel speeds
# (truth[3..4]) against the 20 Hz encoder readings; the yaw rate (truth[2])
# against the 70 Hz gyro; the motor currents (truth[8..9]) peak at each change.
# Element order of plant.truth: [v_x, v_y, omega, w_L, w_R, x, y, heading, i_L, i_R].
diagram: jackal_pwm_drive
time:
  duration: 10.0
  solver: cvode-bdf
  rtol: 1.0e-6
  atol: 1.0e-8
blocks:
  straight: {type: step, time: 0.5, before: [0, 0], after: [0.3, 0.3]}
  turn: {type: step, time: 3.0, before: [0, 0], after: [-0.15, 0.05]}     # -> [0.15, 0.35]
  release: {type: step, time: 7.0, before: [0, 0], after: [-0.15, -0.35]}  # -> [0, 0]
  pwm: {type: sum, signs: "+++"}
  plant: {type: jackal_sim, include: ../diagrams/plants/jackal.yaml, mode: pwm}
wires:
  - straight.out -> pwm.in1
  - turn.out -> pwm.in2
  - release.out -> pwm.in3
  - pwm.out -> plant.command
log:
  rate: 100
  signals: [pwm.out, plant.truth, plant.encoders, plant.imu]
plot:
  - {title: "PWM command [left, right]", signals: [pwm.out]}
  - {title: "trajectory: x, y (m) and heading (rad)", signals: ["plant.truth[5]", "plant.truth[6]", "plant.truth[7]"]}
  - {title: "wheel speeds: true and encoders (rad/s)", signals: ["plant.truth[3]", "plant.truth[4]", plant.encoders]}
  - {title: "yaw rate: true and gyro (rad/s)", signals: ["plant.truth[2]", "plant.imu[0]"]}
  - {title: "motor currents (A)", signals: ["plant.truth[8]", "plant.truth[9]"]}
