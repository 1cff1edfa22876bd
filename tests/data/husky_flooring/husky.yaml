# A Clearpath Husky A200 as a jackal_sim (the same four-wheel skid-steer model, the
# Husky's numbers), in velocity mode: the diagram that fit.yaml beside this file fits to
# the BorealTC recordings on indoor flooring (PROVENANCE.md). The recordings give the
# measured wheel speeds (m/s at the tread) and the IMU's yaw rate, no commands: `cmd` is
# replaced by the measured wheel speeds, which the MCU PID tracks, and the simulated
# gyro is compared with the recorded one; what is fitted is how the floor turns a wheel
# speed difference into a yaw rate (the lateral friction against the longitudinal one)
# and the IMU's lag behind the wheel speeds.
# Sources: [urdf] github.com/husky/husky, husky_description/urdf/husky_macro.urdf.xacro
#          and wheel.urdf.xacro; [reina] the motor constants BorealTC's utils/constants.py
#          takes from Reina et al. 2016 (doi 10.1080/00423114.2016.1203961);
#          the rest are the Jackal's (diagrams/plants/jackal.yaml).
diagram: husky-flooring
params:
  mu_lateral: 0.39   # the floor's lateral friction coefficient, static = kinetic (fitted)
time: {duration: 10, solver: cvode-bdf, rtol: 1.0e-4, atol: 1.0e-6}
blocks:
  cmd: {type: constant, value: [0, 0]}     # replaced by the recorded velL, velR (m/s)
  to_wheels: {type: gain, k: 6.0569352}    # 1 / wheel radius: m/s at the tread -> rad/s
  plant:
    type: jackal_sim
    include: ../../../diagrams/plants/jackal.yaml
    mode: velocity
    mass: 56.582               # kg [urdf]: inertial link 46.034 + 4 wheels x 2.637
    yaw_inertia: 3.68          # kg m^2 [urdf]: izz 2.0296 + 4 x (0.02467 + 2.637 (a^2 + c^2))
    wheelbase: 0.512           # m [urdf]
    track: 0.5708              # m [urdf]
    wheel_radius: 0.1651       # m [urdf]
    wheel_inertia: 0.04411     # kg m^2 [urdf]: wheel iyy
    battery_voltage: 24        # V [reina]
    motor_resistance: 0.46     # ohm [reina]
    motor_inductance: 0.22e-3  # H [reina]
    motor_torque_constant: 0.044  # N m/A [reina]
    gear_ratio: 78.71          # [reina]
    imu_rate: 100              # Hz: the recordings' IMU rows
    mcu_rate: 200              # Hz [chosen]: the Husky's MCU loop is not public
    mu_kinetic: [0.5, $mu_lateral]   # longitudinal [urdf of the Jackal, kept], lateral fitted
    mu_static: [0.5, $mu_lateral]    # static = kinetic: no static peak (docs/fitting.md)
wires:
  - cmd.out -> to_wheels.in
  - to_wheels.out -> plant.command
log: {rate: 50, signals: ["plant.imu[0]", "plant.truth[2]"]}
