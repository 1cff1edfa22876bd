#!/usr/bin/env bash
# Installs every build, test and plotting dependency from Debian 12 packages.
# Run as root on a fresh Debian 12 machine (no other download is needed).
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libsundials-dev libfmt-dev catch2 libyaml-cpp-dev libcli11-dev
  libnlopt-cxx-dev  # `aidrive tune`: NLopt (C library and its C++ header)
  gnuplot-nox
  libceres-dev  # aidrive fit: nonlinear least squares (analysis/fit*.cpp)
  clang libclang-rt-14-dev
  ros-core-dev libsensor-msgs-dev python3-genmsg python3-gencpp
  librosbag-storage-dev python3-rosbag
  libstd-msgs-dev  # ros_publish: std_msgs/Float64MultiArray
  cyclonedds-dev cyclonedds-tools  # jackal_ros2: ROS 2 over plain DDS (C API, idlc)
  tshark  # the ROS 2 wire tests decode the RTPS traffic with Wireshark's dissector
  python3-dev pybind11-dev python3-pybind11 python3-numpy  # the Python package (python/)
  python3-pandas python3-pytest python3-matplotlib         # its DataFrames, tests, example
  slurm-wlm munge iproute2  # studies on SLURM: the one-node test cluster (scripts/slurm-local.sh)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "aidrive: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  # tshark: no setuid dumpcap group (the tests capture loopback as the user who runs them).
  echo "wireshark-common wireshark-common/install-setuid boolean false" | debconf-set-selections
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "aidrive: all Debian dependencies are installed"
fi
