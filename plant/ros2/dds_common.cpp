#include "plant/ros2/dds_common.hpp"

#include <fmt/format.h>

#include <cctype>
#include <chrono>
#include <cstdlib>

#include "engine/errors.hpp"

namespace aidrive::dds_io {

std::string ros2_topic(const std::string& ns, const std::string& name) {
  if (!name.empty() && name.front() == '/') return "rt" + name;
  std::string full = "rt";
  if (!ns.empty()) full += (ns.front() == '/' ? "" : "/") + ns;
  return full + "/" + name;
}

std::string ros2_name_error(const std::string& name) {
  if (name.empty()) return "it is empty";
  if (name.back() == '/' && name != "/") return "it ends with '/'";
  std::size_t token_start = name.front() == '/' ? 1 : 0;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '/') {
      if (i > 0 && name[i - 1] == '/') return fmt::format("'//' at character {}", i);
      token_start = i + 1;
      continue;
    }
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_')
      return fmt::format("character {} '{}' is not a letter, digit, '_' or '/'", i + 1, c);
    if (i == token_start && std::isdigit(static_cast<unsigned char>(c)))
      return fmt::format("a name part starts with the digit '{}'", c);
  }
  return {};
}

void require_ros2_name(const Params& p, const std::string& param, const std::string& value,
                       bool allow_empty) {
  if (value.empty()) {
    p.require(allow_empty, param, "must not be empty");
    return;
  }
  const std::string why = ros2_name_error(value);
  p.require(why.empty(), param, "'" + value + "' is not a ROS 2 name: " + why);
}

Reliability parse_reliability(const Params& p, const std::string& name, Reliability fallback) {
  if (!p.has(name)) return fallback;
  const std::string r = p.string(name);
  if (r == "reliable") return Reliability::reliable;
  if (r == "best_effort") return Reliability::best_effort;
  p.fail(name, "expected reliable or best_effort, got '" + r + "'");
}

const char* reliability_name(Reliability r) {
  return r == Reliability::reliable ? "reliable" : "best_effort";
}

Route parse_route(const Params& p, const std::string& name) {
  const std::string r = p.string(name, "cmd_drive");
  if (r == "cmd_drive") return Route::cmd_drive;
  if (r == "cmd_vel") return Route::cmd_vel;
  p.fail(name, "expected cmd_drive or cmd_vel, got '" + r + "'");
}

TwistType parse_twist_type(const Params& p, const std::string& name) {
  const std::string t = p.string(name, "twist_stamped");
  if (t == "twist") return TwistType::twist;
  if (t == "twist_stamped") return TwistType::twist_stamped;
  p.fail(name, "expected twist (Humble) or twist_stamped (Jazzy), got '" + t + "'");
}

const char* twist_type_name(TwistType t) {
  return t == TwistType::twist ? "geometry_msgs::msg::dds_::Twist_"
                               : "geometry_msgs::msg::dds_::TwistStamped_";
}

const char* twist_message(TwistType t) {
  return t == TwistType::twist ? "geometry_msgs/msg/Twist" : "geometry_msgs/msg/TwistStamped";
}

dds_qos_t* ros2_qos(Reliability reliability, int depth) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(
      q,
      reliability == Reliability::reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
      DDS_MSECS(100));
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  return q;
}

int domain_id(const Params& p) {
  if (p.has("domain")) {
    const int d = p.integer("domain");
    p.require(d >= 0 && d <= 232, "domain", "must be a DDS domain id in [0, 232]");
    return d;
  }
  if (const char* env = std::getenv("ROS_DOMAIN_ID"); env && *env) {
    char* end = nullptr;
    const long d = std::strtol(env, &end, 10);
    if (*end != '\0' || d < 0 || d > 232)
      p.fail("domain", fmt::format("ROS_DOMAIN_ID = '{}' is not a domain id in [0, 232]", env));
    return static_cast<int>(d);
  }
  return 0;
}

void wall_stamp(std::int32_t& sec, std::uint32_t& nanosec) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  sec = static_cast<std::int32_t>(ns / 1000000000);
  nanosec = static_cast<std::uint32_t>(ns % 1000000000);
}

const char* policy_name(dds_qos_policy_id_t id) {
  switch (id) {
    case DDS_DURABILITY_QOS_POLICY_ID:
      return "durability";
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case DDS_HISTORY_QOS_POLICY_ID:
      return "history";
    case DDS_DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case DDS_LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case DDS_OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case DDS_PARTITION_QOS_POLICY_ID:
      return "partition";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID:
      return "destination order";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "data representation";
    case DDS_PRESENTATION_QOS_POLICY_ID:
      return "presentation";
    case DDS_LATENCYBUDGET_QOS_POLICY_ID:
      return "latency budget";
    default:
      return "another policy";
  }
}

std::string guid_text(const dds_guid_t& g) {
  std::string s;
  for (int i = 0; i < 16; ++i) {
    if (i == 12) s += ':';
    s += fmt::format("{:02x}", g.v[i]);
  }
  return s;
}

std::string dds_error(dds_return_t rc) {
  return dds_strretcode(rc);
}

Participant::Participant(int domain, const std::string& who) : domain_(domain) {
  handle_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (handle_ < 0)
    throw RuntimeError(
        fmt::format("{}: cannot create a DDS participant in domain {}: {} (check CYCLONEDDS_URI)",
                    who, domain, dds_error(handle_)));
}

Participant::~Participant() {
  close();
}

void Participant::close() {
  if (handle_ > 0) dds_delete(handle_);
  handle_ = 0;
}

dds_entity_t make_topic(dds_entity_t participant, const dds_topic_descriptor_t* desc,
                        const std::string& name, const std::string& who) {
  const dds_entity_t t = dds_create_topic(participant, desc, name.c_str(), nullptr, nullptr);
  if (t < 0)
    throw RuntimeError(
        fmt::format("{}: cannot create the DDS topic {}: {}", who, name, dds_error(t)));
  return t;
}

}  // namespace aidrive::dds_io
