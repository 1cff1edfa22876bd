// Test support for the ROS 2 (DDS) tests: loopback only. Each test process has a DDS
// domain of its own (from its pid) and a Cyclone configuration for `lo` without
// multicast (unicast discovery to 127.0.0.1 with automatic participant indices), put in
// this process's environment and in each child's, so that tests running in parallel
// never see each other. The robot's side is played by this process (DriveRecorder,
// FakeRobot) or by jackal_sim_node2; the programs run as children stopped by their pid.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "plant/ros/local_ros.hpp"
#include "plant/ros2/dds_common.hpp"

namespace aidrive::test {

using ros_io::ChildProcess;
using ros_io::run_program;
using ros_io::TempDir;
using ros_io::wait_until;

/// CYCLONEDDS_URI and ROS_DOMAIN_ID of this test process, for its children (also put in
/// this process's environment on first use, before its own participants start).
const std::map<std::string, std::string>& dds_env();
/// This test process's DDS domain (installs dds_env() first).
int test_domain();

std::string aidrive_cli();
std::string jackal_sim_node2();
std::string source_file(const std::string& relative);
/// argv of `aidrive run <example> --set plant.type=jackal_ros2 --out <out> --no-plot <extra>`.
std::vector<std::string> aidrive_run(
    const std::string& out, std::vector<std::string> extra = {},
    const std::string& example = "examples/hil_velocity_step.yaml");

/// The last row of a CSV log (an aidrive run's log.csv), as numbers.
std::vector<double> last_row(const std::string& path);

/// The DDS topic of the J100 topic `name` in namespace j100_0000.
std::string j100_topic(const std::string& name);

struct DriveRecord {
  signed char mode;
  float left, right;
};

/// A reader of cmd_drive as the MCU's (best effort, keep last 5): every sample received.
class DriveRecorder {
 public:
  DriveRecorder();
  ~DriveRecorder();
  std::vector<DriveRecord> records() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct TwistRecord {
  double v, omega;          ///< linear.x, angular.z
  double other;             ///< the sum of |linear.y|, |linear.z|, |angular.x|, |angular.y|
  double stamp;             ///< TwistStamped's header.stamp, s (0 for Twist)
  std::string frame_id;     ///< TwistStamped's header.frame_id
};

/// A reader of cmd_vel as twist_mux's (reliable, keep last 1) in the given type: every
/// sample received.
class TwistRecorder {
 public:
  explicit TwistRecorder(dds_io::TwistType type);
  ~TwistRecorder();
  std::vector<TwistRecord> records() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The robot's sensor writers in this process, publishing at 50 Hz what the test sets
/// (joint names and velocities, motors/feedback's driver fault; the IMU at rest), with
/// the J100's QoS.
class FakeRobot {
 public:
  FakeRobot();
  ~FakeRobot();
  void set_joints(std::vector<std::string> names, std::vector<double> velocity);
  /// motors/feedback (also written at 50 Hz): whether the right driver reports a fault.
  void set_right_driver_fault(bool fault);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A second writer of cmd_drive (another command source), in its own participant.
class OtherDriveWriter {
 public:
  OtherDriveWriter();
  ~OtherDriveWriter();

 private:
  std::unique_ptr<dds_io::Participant> participant_;
};

/// Waits until the recorder has seen at least `n` samples in `mode`.
bool driving(const DriveRecorder& r, int n = 20, int mode = 0);
/// Whether the records end with at least one zero command in `mode` then MODE_NONE.
bool ends_with_zero_then_none(const std::vector<DriveRecord>& r, int mode = 0);

}  // namespace aidrive::test
