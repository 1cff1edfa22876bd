// The generated jackal_msgs/Drive is the Jackal's: same text, type and md5sum
// (601cf097cd47c174590c366c6ddd5fb3, what the robot's subscriber checks), both in
// the C++ header gen_cpp.py wrote and for the ROS tools (rosmsg).
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "plant/ros/drive_recorder.hpp"
#include "tests/ros/ros_fixture.hpp"

using namespace aidrive;
using namespace std::chrono_literals;

namespace {
constexpr const char* kJackalMd5 = "601cf097cd47c174590c366c6ddd5fb3";

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::map<std::string, std::string> tools_env() {
  return {{"ROS_PACKAGE_PATH", std::string(AIDRIVE_ROS_PACKAGES) + ":/usr/share"},
          {"PYTHONPATH", std::string(AIDRIVE_ROS_PACKAGES) + "/python"}};
}
}  // namespace

TEST_CASE("the generated Drive header declares the Jackal's type, md5sum and text", "[ros]") {
  CHECK(ros_io::DriveRecorder::header_md5sum() == kJackalMd5);
  CHECK(ros_io::DriveRecorder::header_datatype() == "jackal_msgs/Drive");
  CHECK(ros_io::DriveRecorder::header_definition() ==
        file_text(test::source_file("plant/ros/msg/Drive.msg")));
}

TEST_CASE("rosmsg knows jackal_msgs/Drive with the Jackal's md5sum", "[ros]") {
  auto md5 = test::run_program({"rosmsg", "md5", "jackal_msgs/Drive"}, 30s, tools_env());
  INFO(md5.err);
  REQUIRE(md5.code == 0);
  CHECK(md5.out == std::string(kJackalMd5) + "\n");
  auto show = test::run_program({"rosmsg", "show", "jackal_msgs/Drive"}, 30s, tools_env());
  REQUIRE(show.code == 0);
  CHECK(show.out.find("float32[2] drivers") != std::string::npos);
  CHECK(show.out.find("int8 MODE_NONE=-1") != std::string::npos);
}
