// Reads a world file into a WorldSpec, validating every element and attribute:
// unknown, missing, mistyped or out-of-range input raises InputError with the
// file, the line and what was expected.
#ifndef FATHOM_SIM_WORLD_LOADER_H_
#define FATHOM_SIM_WORLD_LOADER_H_

#include <string>
#include <vector>

#include "sim/world_spec.h"

namespace fathom {

// One --set override: a dotted path to an attribute or element text, and a value.
// Path grammar: segment('.'segment)* where segment = element-name ['[' selector ']'];
// the selector is an index (0-based, among same-named siblings) or the value of
// the element's name= (or file= for plugins); the last segment names an
// attribute, or a child element whose text is replaced. Examples:
//   physics.duration=60      vehicle[rov].pose.xyz="0 0 5"
//   vehicle.plugin[scripted_wrench].constant[1].wrench="0 0 0 0 0 1"
struct SetOverride {
  std::string path;
  std::string value;
};
SetOverride ParseSetOverride(const std::string& arg);  // "path=value"

WorldSpec LoadWorldFile(const std::string& path, const std::vector<SetOverride>& overrides = {});
// For tests: parse from a string, as if it were the file `path`.
WorldSpec LoadWorldString(const std::string& xml, const std::string& path,
                          const std::vector<SetOverride>& overrides = {});

}  // namespace fathom

#endif  // FATHOM_SIM_WORLD_LOADER_H_
