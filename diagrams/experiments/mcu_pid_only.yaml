# The simulated Jackal without active inference: the MCU wheel-speed PID (velocity mode,
# control mode 2) given the wheel speeds of the circle command directly, stepped at
# t = 1 s; the kinematics (eq. 4.6) turn (v, omega) = (0.2, 0.4) into (0.894, 3.188) rad/s.
# A baseline for the experiments: whatever oscillation appears here is the plant's own
# (wheel-ground stick-slip through the compliant drivetrain), not a controller's.
#   aidrive run diagrams/experiments/mcu_pid_only.yaml
#   aidrive run diagrams/experiments/mcu_pid_only.yaml --set 'cmd.after=[-1.147,1.147]'   # pivot
diagram: mcu_pid_only
params:
  r: 0.098
  b: 0.5621
time:
  duration: 6.0
  solver: cvode-bdf
  rtol: 1.0e-6
  atol: 1.0e-8
blocks:
  twist: {type: step, time: 1.0, before: [0, 0, 0], after: [0.2, 0, 0.4]}
  cmd: {type: kinematic_map, direction: body_to_wheels, r: $r, b: $b}
  plant: {type: jackal_sim, include: ../plants/jackal.yaml, mode: velocity}
wires:
  - twist.out -> cmd.in
  - cmd.out -> plant.command
log:
  rate: 500
  signals: [twist.out, cmd.out, plant.truth, plant.encoders, plant.imu]
plot:
  - {title: "body: gyro, true omega and v_x, command", signals: ["plant.imu[0]", "plant.truth[2]", "plant.truth[0]", "twist.out[2]", "twist.out[0]"]}
  - {title: "wheel speeds (rad/s): command, encoders (motor side), true wheels", signals: [cmd.out, plant.encoders, "plant.truth[3]", "plant.truth[4]"]}
