# The diagram bench_ros_latency runs with the aidrive CLI: the encoders, as received
# on /joint_states, go straight back out as the velocity command on /cmd_drive (a
# unit gain), so that each /cmd_drive names the /joint_states message it came from.
diagram: bench-ros-latency
time:
  duration: 10.0
blocks:
  plant:  {type: jackal_ros, mode: velocity, rate: 500, stop_hold: 0.01}
  echo:   {type: gain, k: 1}
wires:
  - plant.encoders -> echo.in
  - echo.out -> plant.command
log:
  rate: 500
  signals: [plant.encoders, echo.out]
