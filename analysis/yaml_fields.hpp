// Checked readers of the fields of study and tune files: each error names the place
// (file:line:col) and, for a mapping's keys, the nearest allowed one.
#pragma once

#include <string>
#include <vector>

#include "analysis/plot.hpp"
#include "engine/loader.hpp"

namespace YAML {
class Node;
}

namespace aidrive::yaml_fields {

/// "file:line:col" of a node ("file" when it has no mark).
std::string at(const YAML::Node& n, const std::string& file);
std::string text(const YAML::Node& n, const std::string& file, const std::string& what);
double number(const YAML::Node& n, const std::string& file, const std::string& what);
bool flag(const YAML::Node& n, const std::string& file, const std::string& what);
/// A `set:` list of key=value strings (none when `n` is undefined).
std::vector<Override> overrides(const YAML::Node& n, const std::string& file);
/// Every key of the mapping `n` is one of `allowed` (else InputError at the key).
void check_keys(const YAML::Node& n, const std::string& file, const std::string& what,
                const std::vector<std::string>& allowed);
/// `compare:` panels: {title, signals: [...], range: [lo, hi]} or a bare signal name.
std::vector<ComparePanel> panels(const YAML::Node& n, const std::string& file);

}  // namespace aidrive::yaml_fields
