# The diagram jackal_sim_node2 runs: the simulated Jackal served on a J100's ROS 2 DDS
# topics, against the wall clock. Block names are fixed (the node looks them up):
#   robot   ros2_robot_side: cmd_drive -> command [mode, left, right] (the MCU's side),
#           cmd_vel -> [velocity mode, w_L, w_R] (twist_mux + the diff-drive controller);
#           encoders, imu -> platform/joint_states, sensors/imu_0/data
#   plant   jackal_sim in mode mcu (each command in its own Drive mode), its parameters
#           from diagrams/plants/jackal.yaml
# The node sets robot.joint_states_rate and robot.imu_rate from the plant's encoder and
# IMU blocks, robot.wheel_radius and robot.wheel_separation from its geometry; anything
# else: --set block.param=value.
diagram: jackal-sim-node2
time:
  duration: 1.0e7            # s: runs until it is stopped (Ctrl-C, SIGTERM)
  solver: cvode-bdf
blocks:
  robot: {type: ros2_robot_side, rate: 1000, timeout: 0.5}
  plant: {type: jackal_sim, include: ../../../diagrams/plants/jackal.yaml, mode: mcu}
wires:
  - robot.command -> plant.command
  - plant.encoders -> robot.encoders
  - plant.imu -> robot.imu
log:                         # written only with --log DIR
  rate: 50
  signals: [robot.command, plant.encoders, plant.imu, plant.truth]
