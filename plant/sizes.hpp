// Port-size helpers shared by the plant blocks: most plant blocks carry one
// value per drive side (or per motor), so several of their ports share one size.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

namespace aidrive {

/// The listed input and output ports share one size: fill unknown (-1) ones from
/// a known one (infer_sizes helper).
void unify_sizes(std::vector<int>& in, std::vector<int>& out, std::initializer_list<int> ins,
                 std::initializer_list<int> outs);

/// Throws an InputError "block 'b' (type): port 'p' has size s, expected e" unless s == e.
void check_port_size(const std::string& block, const std::string& type, const std::string& port,
                     int size, int expected);

}  // namespace aidrive
