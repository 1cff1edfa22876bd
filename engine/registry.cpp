#include "engine/registry.hpp"

namespace aidrive {

void Registry::add(BlockDoc doc, Factory make) {
  std::string type = doc.type;
  entries_[type] = Entry{std::move(doc), std::move(make)};
}

const Registry::Entry* Registry::find(const std::string& type) const {
  auto it = entries_.find(type);
  return it == entries_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::types() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : entries_) out.push_back(k);
  return out;
}

}  // namespace aidrive
