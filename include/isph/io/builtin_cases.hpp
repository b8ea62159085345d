#pragma once
// The case files under cases/NAME/case.toml, compiled into the library.
#include <string>
#include <vector>

namespace isph::io {

struct BuiltinCase {
  std::string name;
  std::string toml;
};

/// Every built-in case, sorted by name.
const std::vector<BuiltinCase>& builtin_cases();

}  // namespace isph::io
