// What jackal_ros2 and jackal_sim_node2 put on the wire, read back by an implementation
// no one here wrote: Wireshark's RTPS dissector (tshark) on a loopback capture (dumpcap)
// of a short HIL run. Each endpoint's discovery data must announce the topic name, type
// name, reliability, durability, history and data representation of a J100's topic
// (ROS 2 naming: "rt/<namespace>/<name>", "<pkg>::msg::dds_::<Msg>_"; QoS as the J100:
// cmd_drive best effort, keep last 5; joint states reliable; XCDR1), and each Drive
// sample must be 16 bytes: the CDR_LE encapsulation, the mode, 3 bytes of padding and
// the two drivers as little-endian floats.
#include <signal.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include "tests/ros2/dds_fixture.hpp"

using namespace aidrive;
using namespace std::chrono_literals;
using Catch::Matchers::Contains;

namespace {

/// One endpoint as the dissector decoded its discovery data (DATA(w) or DATA(r)).
struct Announced {
  std::string type, reliability, durability, history, depth, representation;
  auto key() const {
    return std::tie(type, reliability, durability, history, depth, representation);
  }
  bool operator<(const Announced& o) const { return key() < o.key(); }
};

std::string after(const std::string& text, const std::string& anchor, const std::regex& field) {
  const auto at = text.find(anchor);
  if (at == std::string::npos) return "(none)";
  std::smatch m;
  const std::string rest = text.substr(at);
  return std::regex_search(rest, m, field) ? m[1].str() : "(none)";
}

/// The tshark -V text cut into its DATA submessages.
std::vector<std::string> submessages(const std::string& decoded) {
  std::vector<std::string> out;
  std::size_t at = decoded.find("submessageId: DATA");
  while (at != std::string::npos) {
    const std::size_t next = decoded.find("submessageId:", at + 1);
    out.push_back(decoded.substr(at, next == std::string::npos ? std::string::npos : next - at));
    at = decoded.find("submessageId: DATA", at + 1);
  }
  return out;
}

/// ("w" | "r", topic) -> every distinct announcement of it.
std::map<std::pair<std::string, std::string>, std::set<Announced>> endpoints(
    const std::vector<std::string>& subs) {
  const std::regex topic(R"(\n\s+topic: (\S+))"), type(R"(typeName: (\S+))"),
      kind(R"(Kind: (\w+))"), durability(R"(Durability: (\w+))"), depth(R"(Depth: (\d+))"),
      representation(R"(\[0\]: (\w+))");
  std::map<std::pair<std::string, std::string>, std::set<Announced>> out;
  for (const auto& s : subs) {
    const bool w =
        s.find("writerEntityId: ENTITYID_BUILTIN_PUBLICATIONS_WRITER") != std::string::npos;
    const bool r =
        s.find("writerEntityId: ENTITYID_BUILTIN_SUBSCRIPTIONS_WRITER") != std::string::npos;
    std::smatch m;
    if (!(w || r) || !std::regex_search(s, m, topic)) continue;
    Announced a{after(s, "PID_TYPE_NAME", type),
                after(s, "PID_RELIABILITY\n", kind),
                after(s, "PID_DURABILITY\n", durability),
                after(s, "PID_HISTORY\n", kind),
                after(s, "PID_HISTORY\n", depth),
                after(s, "PID_DATA_REPRESENTATION\n", representation)};
    out[{w ? "w" : "r", m[1].str()}].insert(a);
  }
  return out;
}

/// The serialized payloads (hex, after the 4-byte encapsulation) of the samples of `topic`.
std::vector<std::string> samples(const std::vector<std::string>& subs, const std::string& topic) {
  const std::regex data(
      R"(encapsulation kind: CDR_LE \(0x0001\)\n\s+encapsulation options: 0x0000\n\s+serializedData: ([0-9a-f]+))");
  std::vector<std::string> out;
  for (const auto& s : subs) {
    std::smatch m;
    if (s.find("[topic: " + topic + "]") != std::string::npos && std::regex_search(s, m, data))
      out.push_back(m[1].str());
  }
  return out;
}

using Endpoints = std::map<std::pair<std::string, std::string>, std::set<Announced>>;

const std::string be = "BEST_EFFORT_RELIABILITY_QOS", rel = "RELIABLE_RELIABILITY_QOS",
                  vol = "VOLATILE_DURABILITY_QOS", last = "KEEP_LAST_HISTORY_QOS",
                  xcdr1 = "XCDR_DATA_REPRESENTATION";

/// That the writer ("w") or reader ("r") of the J100 topic `name` announced exactly
/// `expected` (one announcement per type written on it).
void check_endpoint(const Endpoints& eps, const char* kind, const std::string& name,
                    const std::set<Announced>& expected) {
  INFO(kind << " " << name);
  const auto it = eps.find({kind, test::j100_topic(name)});
  REQUIRE(it != eps.end());
  REQUIRE(it->second.size() == expected.size());  // every announcement of a type the same
  auto want = expected.begin();
  for (const Announced& a : it->second) {
    CHECK(a.type == want->type);
    CHECK(a.reliability == want->reliability);
    CHECK(a.durability == want->durability);
    CHECK(a.history == want->history);
    CHECK(a.depth == want->depth);
    CHECK(a.representation == want->representation);
    ++want;
  }
}

/// The serialized payloads (hex, after the 4-byte encapsulation) of the samples of `topic`
/// in full, from the dissector's fields (its -V text shortens data beyond 36 bytes); a
/// packet that also carries another topic's submessages is left out.
std::vector<std::string> full_samples(const std::string& pcap, const std::string& topic) {
  auto fields = test::run_program({"tshark", "-r", pcap, "--enable-heuristic", "rtps_udp", "-Y",
                                   "rtps.issueData", "-T", "fields", "-e", "rtps.param.topicName",
                                   "-e", "rtps.issueData", "-E", "separator=|"},
                                  60s, test::dds_env());
  REQUIRE(fields.code == 0);
  std::vector<std::string> out;
  std::istringstream lines(fields.out);
  for (std::string line; std::getline(lines, line);) {
    const auto bar = line.find('|');
    if (bar == std::string::npos) continue;
    std::istringstream topics(line.substr(0, bar)), data(line.substr(bar + 1));
    bool only_this = true;
    for (std::string t; std::getline(topics, t, ',');) only_this = only_this && t == topic;
    if (!only_this) continue;
    for (std::string d; std::getline(data, d, ',');) out.push_back(d);
  }
  return out;
}

/// The DATA submessages of a loopback capture (dumpcap, this domain's ports) taken while
/// `runs` runs, as Wireshark's RTPS dissector decodes them.
std::vector<std::string> captured(const std::string& dir, const std::function<void()>& runs) {
  const auto& env = test::dds_env();
  const std::string pcap = dir + "/cap.pcapng";
  const int base = 7400 + 250 * test::test_domain();  // this domain's ports (DDS-RTPS 9.6.1.1)
  test::ChildProcess capture(
      {"dumpcap", "-i", "lo", "-f",
       "udp portrange " + std::to_string(base) + "-" + std::to_string(base + 249), "-w", pcap},
      dir + "/dumpcap", env);
  REQUIRE(test::wait_until([&] { return capture.err().find("File:") != std::string::npos; }, 10s));
  runs();
  // libpcap hands dumpcap the loopback packets in blocks (on a timeout when traffic
  // stops): stop it only once the file has stopped growing, or the run's last samples
  // (the stop sequence) are still in the kernel's ring.
  std::uintmax_t size = 0;
  auto steady_since = std::chrono::steady_clock::now();
  test::wait_until(
      [&] {
        std::error_code ec;
        const auto now_size = std::filesystem::file_size(pcap, ec);
        if (now_size != size) {
          size = now_size;
          steady_since = std::chrono::steady_clock::now();
        }
        return std::chrono::steady_clock::now() - steady_since > 1500ms;
      },
      10s);
  capture.signal(SIGINT);
  REQUIRE(capture.wait(10s) == 0);
  auto decoded = test::run_program(
      {"tshark", "-r", pcap, "--enable-heuristic", "rtps_udp", "-Y", "rtps", "-V"}, 60s, env);
  REQUIRE(decoded.code == 0);
  return submessages(decoded.out);
}

}  // namespace

TEST_CASE(
    "on the wire (Wireshark's RTPS dissector) each endpoint announces a J100's topic name, type "
    "name, QoS and XCDR1, and a Drive sample is 16 bytes of CDR_LE with the mode and drivers sent",
    "[ros2]") {
  test::TempDir dir("aidrive_ros2_wire");
  // [2, 3] rad/s from t = 0.2 s, then the stop sequence at t = 0.5 s.
  const auto subs = captured(dir.path(), [&] {
    test::ChildProcess node({test::jackal_sim_node2()}, dir.path() + "/node", test::dds_env());
    auto run =
        test::run_program(test::aidrive_run(dir.path() + "/run",
                                            {"--set", "time.duration=0.5", "--set", "up.time=0.2"}),
                          30s, test::dds_env());
    INFO(run.out << run.err);
    REQUIRE(run.code == 0);
  });
  const auto eps = endpoints(subs);
  auto check = [&](const char* kind, const std::string& name, const Announced& expected) {
    check_endpoint(eps, kind, name, {expected});
  };
  const std::string drive = "clearpath_platform_msgs::msg::dds_::Drive_",
                    joints = "sensor_msgs::msg::dds_::JointState_",
                    imu = "sensor_msgs::msg::dds_::Imu_";
  // jackal_ros2's endpoints
  check("w", "platform/motors/cmd_drive", {drive, be, vol, last, "5", xcdr1});
  check("r", "platform/joint_states", {joints, rel, vol, last, "5", xcdr1});
  check("r", "sensors/imu_0/data", {imu, rel, vol, last, "5", xcdr1});
  // jackal_sim_node2's, as the robot's
  check("r", "platform/motors/cmd_drive", {drive, be, vol, last, "5", xcdr1});
  check("w", "platform/joint_states", {joints, rel, vol, last, "1", xcdr1});
  check("w", "sensors/imu_0/data", {imu, rel, vol, last, "5", xcdr1});

  const auto drives = samples(subs, test::j100_topic("platform/motors/cmd_drive"));
  REQUIRE(!drives.empty());
  for (const auto& d : drives) CHECK(d.size() == 24);  // 12 bytes after the 4-byte encapsulation
  // mode 0 (velocity) | 3 padding bytes | 2.0f | 3.0f, little-endian
  CHECK(std::count(drives.begin(), drives.end(), "000000000000004000004040") > 10);
  // the stop sequence: zero in velocity mode, then MODE_NONE (-1) with zero drivers
  CHECK(std::find(drives.begin(), drives.end(), "000000000000000000000000") != drives.end());
  INFO(drives.size() << " Drive samples");
  CHECK(drives.back() == "ff0000000000000000000000");
}

TEST_CASE(
    "on the wire (Wireshark's RTPS dissector) the cmd_vel endpoints announce twist_mux's input "
    "with Twist or TwistStamped, reliable, and a sample is the CDR_LE layout of the body "
    "velocity sent",
    "[ros2]") {
  test::TempDir dir("aidrive_ros2_wire_twist");
  // One run in each type, [0.3, 0.6] from t = 0.2 s, the stop at t = 0.5 s.
  const auto subs = captured(dir.path(), [&] {
    for (const std::string type : {"twist", "twist_stamped"}) {
      test::ChildProcess node({test::jackal_sim_node2(), "--set", "robot.cmd_vel_type=" + type},
                              dir.path() + "/node_" + type, test::dds_env());
      auto run = test::run_program(
          test::aidrive_run(dir.path() + "/run_" + type,
                            {"--set", "time.duration=0.5", "--set", "up.time=0.2", "--set",
                             "plant.route=cmd_vel", "--set", "plant.mode=twist", "--set",
                             "plant.cmd_vel_type=" + type, "--set", "up.after=[0.3,0.6]"}),
          30s, test::dds_env());
      INFO(run.out << run.err);
      REQUIRE(run.code == 0);
    }
  });
  const Endpoints eps = endpoints(subs);
  const std::string twist = "geometry_msgs::msg::dds_::Twist_",
                    stamped = "geometry_msgs::msg::dds_::TwistStamped_";
  // jackal_ros2's writers: reliable, keep last 10 (a ROS 2 publisher's default)
  check_endpoint(eps, "w", "cmd_vel",
                 {{twist, rel, vol, last, "10", xcdr1}, {stamped, rel, vol, last, "10", xcdr1}});
  // jackal_sim_node2's readers, as twist_mux's: reliable, keep last 1
  check_endpoint(eps, "r", "cmd_vel",
                 {{twist, rel, vol, last, "1", xcdr1}, {stamped, rel, vol, last, "1", xcdr1}});

  // linear (x, y, z), angular (x, y, z): six little-endian doubles, 0.3 and 0.6 at x and z.
  const std::string moving = "333333333333d33f" + std::string(64, '0') + "333333333333e33f";
  const std::string zero(96, '0');
  std::vector<std::string> plain, with_header;
  // 48 bytes a Twist, 72 a TwistStamped (below); the packets' other submessages (discovery
  // data sent along) have other sizes.
  for (const auto& d : full_samples(dir.path() + "/cap.pcapng", test::j100_topic("cmd_vel")))
    if (d.size() == 96 || d.size() == 144) (d.size() == 96 ? plain : with_header).push_back(d);
  INFO(plain.size() << " Twist, " << with_header.size() << " TwistStamped samples");
  REQUIRE(!plain.empty());
  REQUIRE(!with_header.empty());
  CHECK(std::count(plain.begin(), plain.end(), moving) > 10);
  CHECK(plain.back() == zero);
  // TwistStamped: stamp (sec, nanosec) | frame_id as CDR string: length 10, "base_link\0" |
  // 2 bytes padding to the doubles' 8-byte alignment | the Twist: 72 bytes.
  const std::string frame = "0a000000" "626173655f6c696e6b00" "0000";
  int stamped_moving = 0;
  for (const auto& d : with_header) {
    CHECK(d.substr(0, 16) != std::string(16, '0'));  // a stamp
    CHECK(d.substr(16, 32) == frame);
    stamped_moving += d.substr(48) == moving;
  }
  CHECK(stamped_moving > 10);
  CHECK(with_header.back().substr(48) == zero);
}
