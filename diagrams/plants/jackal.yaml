# Parameters of the simulated Clearpath Jackal (block type jackal_sim).
# Pull them into a diagram with
#   plant: {type: jackal_sim, include: plants/jackal.yaml, mode: pwm}
# (the path is relative to the including file; entries written in the diagram win).
# This file is the ONLY source of these values: jackal_sim has no C++ defaults for
# them (docs/plant.md, "One source of parameters"). Every value says where it comes
# from, or why it was chosen where the robot's data are not public.
# Sources:
#   [urdf]    github.com/jackal/jackal, jackal_description/urdf/jackal.urdf.xacro
#   [control] github.com/jackal/jackal, jackal_control/config/control.yaml
#   [clearpath] Clearpath Robotics, Jackal UGV product page and user manual
#             (clearpathrobotics.com/jackal-small-unmanned-ground-vehicle/)
#   [thesis]  the MSc thesis on hierarchical active inference on a Clearpath Jackal,
#             TU Delft (code at gitlab.tudelft.nl/active-inference-drive-control), ch. 3.1
# (docs/design.md §5 collects these facts.)
#   [chosen]  not public; chosen as explained, checked by tests/plant

on_box: false       # wheels on the ground; true = suspended on a box (thesis exp. 1, 2)
seed: 1             # sensor noise seed; same seed, same log

# --- power and motors: one brushed DC motor per side ------------------------
battery_voltage: 25.6        # V [clearpath]: nominal battery voltage, applied at PWM 1
motor_resistance: 0.6        # ohm [chosen]: a 100-200 W class 24 V brushed motor
motor_inductance: 0.5e-3     # H [chosen]: electrical time constant L/R = 0.83 ms
motor_torque_constant: 0.051 # N m/A [chosen] with gear_ratio so that PWM 1 on the ground
gear_ratio: 24               # [chosen]   gives about the 2 m/s top speed [clearpath, control]:
                             #   w = (k N V - R tau_f) / ((k N)^2 + R b) = 20.6 rad/s, 2.02 m/s
                             #   (tau_f = drivetrain_coulomb, b = drivetrain_viscous; checked by
                             #   the test "full PWM on the ground drives at about the 2 m/s")
rotor_inertia: 3.0e-5        # kg m^2 [chosen]: typical rotor of that motor class; N^2 J_m = 0.017
wheel_inertia: 0.0024        # kg m^2 [urdf]: wheel iyy (spin axis), mass 0.477 kg

# --- drivetrain, per side at the wheel axle ----------------------------------
transmission_stiffness: 30   # N m/rad [chosen]: gearbox, shafts, front-rear link and tyre carcass
                             #   twist; torsional mode ~14 Hz on the box. Soft enough for the
                             #   stick-slip of slow pivots that the thesis saw on the ground (ch. 7.3)
transmission_damping: 0.6    # N m s/rad [chosen]: damping ratio ~0.9 of the torsional mode on the box,
                             #   ~0.2 with the chassis on the ground (the robot rocks a little on stops)
drivetrain_viscous: 0.02     # N m s/rad [chosen]: gearbox and bearing viscous losses
drivetrain_coulomb: 0.4      # N m [chosen]: gearbox breakaway, ~1 % of the stall torque
drivetrain_coulomb_speed: 0.05  # rad/s [chosen]: tanh smoothing; Jacobian tau_c/(J_1 w_c) ~ 460/s
drivetrain_stribeck_peak: 0  # N m [chosen]: breakaway torque at rest above drivetrain_coulomb (Stribeck);
                             #   0 = no peak, the gearbox friction as above (a fit may need one)
drivetrain_stribeck_speed: 0.5  # rad/s [chosen]: speed over which a peak falls to drivetrain_coulomb

# --- chassis ---------------------------------------------------------------
mass: 18.431                 # kg [clearpath, urdf]: chassis 16.523 + 4 wheels 0.477
yaw_inertia: 0.55            # kg m^2 [clearpath]: urdf chassis izz 0.4485 + wheels at their axles
wheelbase: 0.262             # m [urdf]
track: 0.37559               # m [urdf]
wheel_radius: 0.098          # m [urdf, thesis]
gravity: 9.81                # m/s^2; normal load per wheel = mass gravity / 4 = 45.2 N
front_load_fraction: 0.5     # [chosen]: share of the weight on the front axle; 0.5 = the centre of mass
                             #   at the geometric centre, equal static loads (not public; a fit sets it)
com_height: 0.0              # m [chosen]: centre-of-mass height for the lateral load transfer in a turn;
                             #   0 = none, equal loads in a turn too (not public; a fit sets it)

# --- wheel-ground contact: LuGre bristles per wheel, [longitudinal, lateral] ---
mu_kinetic: [0.5, 0.505]     # [urdf]: the Gazebo model's mu1 = mu2 = 0.5, lateral x 1.01 [thesis]: a pivot's
                             #   virtual width is b = 2 (c^2 + rho^2 a^2) / c (a, c: half wheelbase and
                             #   track, rho = lateral/longitudinal; docs/plant.md): 0.5621 m for rho = 1.01
mu_static: [0.7, 0.707]      # [chosen]: static 1.4 x kinetic, a usual ratio for rubber; makes stick-slip
stribeck_velocity: 0.02      # m/s [chosen]: slip speed of the static-to-kinetic drop (a number, or
                             #   [longitudinal, lateral])
stribeck_exponent: 2         # [chosen]: Gaussian Stribeck curve
bristle_stiffness: [3.0e5, 3.0e5]  # N/m [chosen]: tread stiffness, 0.1 mm deflection at breakaway
bristle_damping: [300, 300]  # N s/m [chosen]: damping ratio ~0.13 of the tread-chassis mode
damping_velocity: 0.05       # m/s [chosen]: bristle damping fades with slip (keeps it passive)
slip_viscous: [0, 0]         # N s/m [chosen]: no viscous slip term (pure Coulomb-Stribeck sliding)

# --- wheel encoders ----------------------------------------------------------
encoder_rate: 20             # Hz [thesis]: /joint_states as available in ROS
encoder_counts_per_rev: 0    # [chosen]: 0 = report the MCU's speed estimate, sampled (resolution
                             #   is not public); e.g. 1152 = 48 CPR motor encoder x 24:1
encoder_noise: 0.02          # rad/s [chosen]: small noise on the reported speed
encoder_latency: 0           # samples [chosen]: no transmission delay modelled by default

# --- IMU -------------------------------------------------------------------------
imu_rate: 70                 # Hz [thesis]
gyro_noise: 0.01             # rad/s [chosen]: MEMS gyro with vibration, per sample at 70 Hz
gyro_bias: 0.0               # rad/s [chosen]: the IMU filter removes the bias at start-up
accel_noise: 0.05            # m/s^2 [chosen]
accel_bias: [0.0, 0.0]       # m/s^2 [chosen]

# --- MCU wheel-speed PID (velocity and twist modes) --------------------------------
mcu_rate: 1000               # Hz [clearpath]: high-rate loop on full-rate encoders (firmware not public)
pid_kp: 0.2                  # PWM per rad/s [chosen]: crossover ~75 Hz on the box
pid_ki: 10.0                 # PWM per rad [chosen]: 3 rad/s step settles in < 0.1 s on the box
pid_kd: 0.0                  # [chosen]: no derivative action
pwm_limit: 1.0               # PWM [chosen]: full voltage available to the PID

# --- twist mode: the stock diff-drive controller ----------------------------------
wheel_separation_multiplier: 1.5  # [control]: wheel separation = 1.5 x track = 0.563 m
