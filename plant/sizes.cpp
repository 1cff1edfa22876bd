#include "plant/sizes.hpp"

#include <fmt/format.h>

#include "engine/errors.hpp"

namespace aidrive {

void unify_sizes(std::vector<int>& in, std::vector<int>& out, std::initializer_list<int> ins,
                 std::initializer_list<int> outs) {
  int known = -1;
  for (int i : ins)
    if (in[i] >= 0) known = in[i];
  for (int o : outs)
    if (out[o] >= 0) known = out[o];
  if (known < 0) return;
  for (int i : ins)
    if (in[i] < 0) in[i] = known;
  for (int o : outs)
    if (out[o] < 0) out[o] = known;
}

void check_port_size(const std::string& block, const std::string& type, const std::string& port,
                     int size, int expected) {
  if (size != expected)
    throw InputError(fmt::format("block '{}' ({}): port '{}' has size {}, expected {}", block, type,
                                 port, size, expected));
}

}  // namespace aidrive
