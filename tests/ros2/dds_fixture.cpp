#include "tests/ros2/dds_fixture.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "jackal_ros2.h"
#include "tests/support/sim_helpers.hpp"

namespace aidrive::test {

using namespace std::chrono_literals;

namespace {

// Cyclone on loopback only: unicast discovery to 127.0.0.1 (automatic participant
// indices are needed for it), and QoS equal to the defaults announced too (for the wire
// check, which reads them from the discovery data).
constexpr const char* kLoopback =
    "<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General><Discovery><Peers><Peer "
    "address=\"127.0.0.1\"/></Peers><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex></Discovery><Compatibility>"
    "<ExplicitlyPublishQosSetToDefault>true</ExplicitlyPublishQosSetToDefault>"
    "</Compatibility></Domain></CycloneDDS>";

// Whether another participant is in `domain` (a leftover of an earlier test process that
// was killed, or a test process whose pid gave the same domain): discovery on loopback
// takes 9-23 ms here; 200 ms is ample.
bool domain_in_use(int domain) {
  dds_io::Participant probe(domain, "the test's domain probe");
  std::this_thread::sleep_for(200ms);
  const dds_entity_t rd =
      dds_create_reader(probe.get(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
  void* buf[8] = {nullptr};
  dds_sample_info_t info[8];
  const int n = dds_read(rd, buf, info, 8, 8);
  if (n > 0) dds_return_loan(rd, buf, n);
  return n > 1;  // itself, and someone else
}

// 1..200: each test process (ctest runs one per test case) a domain of its own, the first
// free one from its pid on.
int own_domain() {
  static const int d = [] {
    ::setenv("CYCLONEDDS_URI", kLoopback, 1);
    int candidate = static_cast<int>(::getpid() % 200);
    for (int tries = 0; tries < 20 && domain_in_use(1 + candidate); ++tries)
      candidate = (candidate + 7) % 200;
    return 1 + candidate;
  }();
  return d;
}

}  // namespace

const std::map<std::string, std::string>& dds_env() {
  static const std::map<std::string, std::string> env = [] {
    const int domain = own_domain();
    std::map<std::string, std::string> e{{"CYCLONEDDS_URI", kLoopback},
                                         {"ROS_DOMAIN_ID", std::to_string(domain)}};
    for (const auto& [k, v] : e) ::setenv(k.c_str(), v.c_str(), 1);
    return e;
  }();
  return env;
}

int test_domain() {
  dds_env();  // this process's own participants use the same configuration
  return own_domain();
}

std::string aidrive_cli() {
  return AIDRIVE_CLI;
}
std::string jackal_sim_node2() {
  return AIDRIVE_JACKAL_SIM_NODE2;
}
std::string source_file(const std::string& relative) {
  return std::string(AIDRIVE_SOURCE_DIR) + "/" + relative;
}

std::vector<std::string> aidrive_run(const std::string& out, std::vector<std::string> extra,
                                     const std::string& example) {
  std::vector<std::string> argv = {
      aidrive_cli(), "run", source_file(example), "--set", "plant.type=jackal_ros2",
      "--out",       out,   "--no-plot"};
  for (auto& e : extra) argv.push_back(std::move(e));
  // The mutation check's fault (tests/mutation), given to the CLI as any user's --set.
  std::ifstream in(source_file(example));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const Override& o : mutation_overrides(text)) {
    argv.push_back("--set");
    argv.push_back(o.key + "=" + o.value);
  }
  return argv;
}

// The last row of a CSV log, as numbers.
std::vector<double> last_row(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::vector<double> v;
  std::istringstream row(last);
  for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::stod(cell));
  return v;
}

std::string j100_topic(const std::string& name) {
  return dds_io::ros2_topic("j100_0000", name);
}

struct DriveRecorder::Impl {
  dds_io::Participant participant{test_domain(), "the test's cmd_drive recorder"};
  mutable std::mutex m;
  std::vector<DriveRecord> records;

  static void on_data(dds_entity_t rd, void* arg) {
    auto* self = static_cast<Impl*>(arg);
    dds_io::take_each<clearpath_platform_msgs_msg_dds__Drive_>(rd, [self](const auto& d) {
      std::lock_guard<std::mutex> lock(self->m);
      self->records.push_back({d.mode, d.drivers[0], d.drivers[1]});
    });
  }

};

DriveRecorder::DriveRecorder() : impl_(std::make_unique<Impl>()) {
  const dds_entity_t p = impl_->participant.get();
  dds_qos_t* q = dds_io::ros2_qos(dds_io::Reliability::best_effort, 5);
  dds_listener_t* l = dds_create_listener(impl_.get());
  dds_lset_data_available(l, &Impl::on_data);
  dds_create_reader(p,
                    dds_io::make_topic(p, &clearpath_platform_msgs_msg_dds__Drive__desc,
                                       j100_topic("platform/motors/cmd_drive"), "recorder"),
                    q, l);
  dds_delete_listener(l);
  dds_delete_qos(q);
}

DriveRecorder::~DriveRecorder() {
  impl_->participant.close();
}

std::vector<DriveRecord> DriveRecorder::records() const {
  std::lock_guard<std::mutex> lock(impl_->m);
  return impl_->records;
}

struct TwistRecorder::Impl {
  dds_io::Participant participant{test_domain(), "the test's cmd_vel recorder"};
  dds_io::TwistType type;
  mutable std::mutex m;
  std::vector<TwistRecord> records;

  explicit Impl(dds_io::TwistType t) : type(t) {}

  void add(const geometry_msgs_msg_dds__Twist_& t, double stamp, const char* frame) {
    std::lock_guard<std::mutex> lock(m);
    records.push_back({t.linear.x, t.angular.z,
                       std::abs(t.linear.y) + std::abs(t.linear.z) + std::abs(t.angular.x) +
                           std::abs(t.angular.y),
                       stamp, frame ? frame : ""});
  }

  static void on_data(dds_entity_t rd, void* arg) {
    auto* self = static_cast<Impl*>(arg);
    if (self->type == dds_io::TwistType::twist)
      dds_io::take_each<geometry_msgs_msg_dds__Twist_>(
          rd, [self](const auto& t) { self->add(t, 0.0, nullptr); });
    else
      dds_io::take_each<geometry_msgs_msg_dds__TwistStamped_>(rd, [self](const auto& s) {
        self->add(s.twist, s.header.stamp.sec + 1e-9 * s.header.stamp.nanosec, s.header.frame_id);
      });
  }

};

TwistRecorder::TwistRecorder(dds_io::TwistType type) : impl_(std::make_unique<Impl>(type)) {
  const dds_entity_t p = impl_->participant.get();
  // Keep last 1 as twist_mux; the listener takes each sample as it arrives.
  dds_qos_t* q = dds_io::ros2_qos(dds_io::Reliability::reliable, 1);
  dds_listener_t* l = dds_create_listener(impl_.get());
  dds_lset_data_available(l, &Impl::on_data);
  const auto* desc = type == dds_io::TwistType::twist ? &geometry_msgs_msg_dds__Twist__desc
                                                      : &geometry_msgs_msg_dds__TwistStamped__desc;
  dds_create_reader(p, dds_io::make_topic(p, desc, j100_topic("cmd_vel"), "recorder"), q, l);
  dds_delete_listener(l);
  dds_delete_qos(q);
}

TwistRecorder::~TwistRecorder() {
  impl_->participant.close();
}

std::vector<TwistRecord> TwistRecorder::records() const {
  std::lock_guard<std::mutex> lock(impl_->m);
  return impl_->records;
}

struct FakeRobot::Impl {
  dds_io::Participant participant{test_domain(), "the test's fake robot"};
  dds_entity_t js = 0, imu = 0, feedback = 0;
  std::atomic<bool> right_fault{false};
  std::mutex m;
  std::vector<std::string> names = {"front_left_wheel_joint", "front_right_wheel_joint",
                                    "rear_left_wheel_joint", "rear_right_wheel_joint"};
  std::vector<double> velocity = {0, 0, 0, 0};
  std::atomic<bool> running{true};
  std::thread loop;

  void publish() {
    sensor_msgs_msg_dds__JointState_ s{};
    sensor_msgs_msg_dds__Imu_ imu_sample{};
    imu_sample.orientation.w = 1;
    imu_sample.header.frame_id = const_cast<char*>("");
    s.header.frame_id = const_cast<char*>("");
    while (running.load()) {
      {
        std::lock_guard<std::mutex> lock(m);
        std::vector<char*> n;
        for (auto& x : names) n.push_back(x.data());
        s.name = {static_cast<uint32_t>(n.size()), static_cast<uint32_t>(n.size()), n.data(),
                  false};
        s.velocity = {static_cast<uint32_t>(velocity.size()),
                      static_cast<uint32_t>(velocity.size()), velocity.data(), false};
        dds_write(js, &s);
      }
      dds_write(imu, &imu_sample);
      clearpath_platform_msgs_msg_dds__Feedback_ f{};
      f.header.frame_id = const_cast<char*>("");
      f.drivers[1].driver_fault = right_fault.load();
      dds_write(feedback, &f);
      std::this_thread::sleep_for(20ms);
    }
  }
};

FakeRobot::FakeRobot() : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  const dds_entity_t p = I.participant.get();
  dds_qos_t* q = dds_io::ros2_qos(dds_io::Reliability::reliable, 5);
  I.js = dds_create_writer(p,
                           dds_io::make_topic(p, &sensor_msgs_msg_dds__JointState__desc,
                                              j100_topic("platform/joint_states"), "fake robot"),
                           q, nullptr);
  I.imu = dds_create_writer(p,
                            dds_io::make_topic(p, &sensor_msgs_msg_dds__Imu__desc,
                                               j100_topic("sensors/imu_0/data"), "fake robot"),
                            q, nullptr);
  dds_delete_qos(q);
  dds_qos_t* be = dds_io::ros2_qos(dds_io::Reliability::best_effort, 5);
  I.feedback =
      dds_create_writer(p,
                        dds_io::make_topic(p, &clearpath_platform_msgs_msg_dds__Feedback__desc,
                                           j100_topic("platform/motors/feedback"), "fake robot"),
                        be, nullptr);
  dds_delete_qos(be);
  I.loop = std::thread([&I] { I.publish(); });
}

FakeRobot::~FakeRobot() {
  impl_->running.store(false);
  impl_->loop.join();
  impl_->participant.close();
}

void FakeRobot::set_joints(std::vector<std::string> names, std::vector<double> velocity) {
  std::lock_guard<std::mutex> lock(impl_->m);
  impl_->names = std::move(names);
  impl_->velocity = std::move(velocity);
}

void FakeRobot::set_right_driver_fault(bool fault) {
  impl_->right_fault.store(fault);
}

OtherDriveWriter::OtherDriveWriter()
    : participant_(std::make_unique<dds_io::Participant>(test_domain(),
                                                         "the test's other cmd_drive writer")) {
  const dds_entity_t p = participant_->get();
  dds_qos_t* q = dds_io::ros2_qos(dds_io::Reliability::best_effort, 5);
  dds_create_writer(p,
                    dds_io::make_topic(p, &clearpath_platform_msgs_msg_dds__Drive__desc,
                                       j100_topic("platform/motors/cmd_drive"), "other writer"),
                    q, nullptr);
  dds_delete_qos(q);
}

OtherDriveWriter::~OtherDriveWriter() = default;

bool driving(const DriveRecorder& r, int n, int mode) {
  return wait_until(
      [&] {
        int seen = 0;
        for (const auto& x : r.records()) seen += x.mode == mode;
        return seen >= n;
      },
      10s);
}

bool ends_with_zero_then_none(const std::vector<DriveRecord>& r, int mode) {
  if (r.size() < 2 || r.back().mode != -1) return false;
  const DriveRecord& z = r[r.size() - 2];
  return z.mode == mode && z.left == 0.0f && z.right == 0.0f;
}

}  // namespace aidrive::test
