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

int Block::add_input(std::string name, int size, std::string doc) {
  inputs_.push_back({std::move(name), size, std::move(doc)});
  return static_cast<int>(inputs_.size()) - 1;
}

int Block::add_output(std::string name, int size, std::string doc) {
  outputs_.push_back({std::move(name), size, std::move(doc)});
  return static_cast<int>(outputs_.size()) - 1;
}

}  // namespace aidrive
