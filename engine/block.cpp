#include "engine/block.hpp"

namespace aidrive {

namespace {
int index_of(const std::vector<Port>& ports, const std::string& name) {
  for (std::size_t i = 0; i < ports.size(); ++i)
    if (ports[i].name == name) return static_cast<int>(i);
  return -1;
}
}  // namespace

int Block::input_index(const std::string& name) const {
  return index_of(inputs_, name);
}
int Block::output_index(const std::string& name) const {
  return index_of(outputs_, name);
}

int Block::add_input(std::string name, int size) {
  inputs_.push_back({std::move(name), size, {}});
  return static_cast<int>(inputs_.size()) - 1;
}

int Block::add_output(std::string name, int size) {
  outputs_.push_back({std::move(name), size, {}});
  return static_cast<int>(outputs_.size()) - 1;
}

std::string state_segment_name(std::initializer_list<StateSegment> segments, int i) {
  for (const auto& seg : segments) {
    if (i < seg.size)
      return seg.scalar && seg.size == 1 ? seg.name : seg.name + "[" + std::to_string(i) + "]";
    i -= seg.size;
  }
  return {};
}

void BlockJacobian::resize(int n, const std::vector<int>& in, const std::vector<int>& out) {
  inputs = static_cast<int>(in.size());
  dx_dx = Eigen::MatrixXd::Zero(n, n);
  dx_du.clear();
  dy_dx.clear();
  dy_du.clear();
  for (int m : in) dx_du.push_back(Eigen::MatrixXd::Zero(n, m));
  for (int p : out) {
    dy_dx.push_back(Eigen::MatrixXd::Zero(p, n));
    for (int m : in) dy_du.push_back(Eigen::MatrixXd::Zero(p, m));
  }
}

void BlockJacobian::set_zero() {
  dx_dx.setZero();
  for (auto* list : {&dx_du, &dy_dx, &dy_du})
    for (auto& m : *list) m.setZero();
}

std::string PortInfo::unit_of(int i) const {
  if (i >= 0 && i < static_cast<int>(components.size()) && !components[i].unit.empty())
    return components[i].unit;
  return unit;
}

std::string PortInfo::label_of(int i) const {
  return i >= 0 && i < static_cast<int>(components.size()) ? components[i].label : std::string();
}

}  // namespace aidrive
