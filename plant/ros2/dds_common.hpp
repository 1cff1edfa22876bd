// What the ROS 2 blocks share on plain Cyclone DDS (C API): ROS 2's naming of topics
// and types on the wire, the QoS of the Jackal's topics, a domain participant, the
// names of QoS policies and GUIDs for messages. ROS 2 itself is not needed: a ROS 2
// node sees a participant that uses this naming as any other DDS application.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <string>

#include "engine/params.hpp"

namespace aidrive::dds_io {

/// The DDS topic of the ROS 2 topic `name` in namespace `ns`: "rt" + the full ROS name
/// (ROS 2's rule, in rmw_cyclonedds' and rmw_fastrtps' namespace_prefix), e.g.
/// ("j100_0000", "platform/motors/cmd_drive") -> "rt/j100_0000/platform/motors/cmd_drive".
/// A `name` starting with '/' is absolute (the namespace is not added).
std::string ros2_topic(const std::string& ns, const std::string& name);

/// Why `name` is not a valid ROS 2 topic or namespace name ("" if it is): tokens of
/// [A-Za-z0-9_] separated by single '/', none starting with a digit, no trailing '/'
/// (ROS 2's rule, rcl_validate_topic_name; '~' and substitutions are not accepted here).
std::string ros2_name_error(const std::string& name);
/// Fails (InputError naming the parameter) unless `value` is a valid ROS 2 name.
void require_ros2_name(const Params& p, const std::string& param, const std::string& value,
                       bool allow_empty = false);

enum class Reliability { best_effort, reliable };
/// `reliable` | `best_effort`, read from parameter `name`.
Reliability parse_reliability(const Params& p, const std::string& name, Reliability fallback);
const char* reliability_name(Reliability r);

/// How commands reach a J100's wheels: cmd_drive (clearpath_platform_msgs/Drive, to the
/// MCU) or cmd_vel (a body velocity, to twist_mux and the platform's diff-drive controller).
enum class Route { cmd_drive, cmd_vel };
/// `cmd_drive` | `cmd_vel`, read from parameter `name` (default cmd_drive).
Route parse_route(const Params& p, const std::string& name = "route");
/// cmd_vel's message: geometry_msgs/Twist (Humble) or TwistStamped (Jazzy).
enum class TwistType { twist, twist_stamped };
/// `twist` | `twist_stamped`, read from parameter `name` (default twist_stamped).
TwistType parse_twist_type(const Params& p, const std::string& name = "cmd_vel_type");
/// The DDS type name of `t` ("geometry_msgs::msg::dds_::TwistStamped_").
const char* twist_type_name(TwistType t);
/// The ROS 2 message of `t` ("geometry_msgs/msg/TwistStamped"), for messages.
const char* twist_message(TwistType t);

/// QoS as ROS 2 sets it: `reliability`, volatile, keep last `depth`, XCDR1 data
/// representation (Fast DDS of Jazzy accepts XCDR1 only). The caller deletes it.
dds_qos_t* ros2_qos(Reliability reliability, int depth);

/// The domain id: parameter `domain` if set, else ROS_DOMAIN_ID (as ROS 2), else 0.
int domain_id(const Params& p);

/// The wall clock (system_clock, ROS time) as a header stamp's sec and nanosec.
void wall_stamp(std::int32_t& sec, std::uint32_t& nanosec);

/// The name of a QoS policy id ("reliability", "durability", ...), for messages.
const char* policy_name(dds_qos_policy_id_t id);
/// A GUID as 32 hex digits, prefix then entity id ("0110...:000003c7").
std::string guid_text(const dds_guid_t& g);
/// The text of a Cyclone return code (dds_strretcode).
std::string dds_error(dds_return_t rc);

/// Takes every sample waiting in reader `rd` (one at a time, on loan) and hands each valid
/// one to `f` as a `const T&` (T: the generated type of the reader's topic).
template <class T, class F>
void take_each(dds_entity_t rd, F&& f) {
  void* buf[1] = {nullptr};
  dds_sample_info_t info[1];
  while (dds_take(rd, buf, info, 1, 1) > 0) {
    if (info[0].valid_data) f(*static_cast<const T*>(buf[0]));
    dds_return_loan(rd, buf, 1);
    buf[0] = nullptr;
  }
}

/// A domain participant, deleted (with its readers, writers and topics) with the guard.
class Participant {
 public:
  /// Throws RuntimeError naming `who` when the participant cannot be created.
  Participant(int domain, const std::string& who);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  dds_entity_t get() const { return handle_; }
  int domain() const { return domain_; }
  /// Deletes it now (idempotent).
  void close();

 private:
  dds_entity_t handle_ = 0;
  int domain_;
};

/// A topic of `desc` named `name` on `participant`; throws RuntimeError naming `who`.
dds_entity_t make_topic(dds_entity_t participant, const dds_topic_descriptor_t* desc,
                        const std::string& name, const std::string& who);

}  // namespace aidrive::dds_io
