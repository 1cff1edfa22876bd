// The Drive modes aidrive sends (jackal_msgs/Drive: MODE_VELOCITY = 0, MODE_PWM = 1,
// MODE_NONE = -1, checked against the generated header in drive_link.cpp).
#pragma once

namespace aidrive::ros_io {

enum class DriveMode : signed char { velocity = 0, pwm = 1, none = -1 };

}  // namespace aidrive::ros_io
