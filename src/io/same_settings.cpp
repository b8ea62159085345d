#include <map>

#include "isph/core/error.hpp"
#include "isph/io/parameters.hpp"

namespace isph::io {

bool same_settings(std::string_view stored, const Parameters& current, const Schema& schema, std::string* why) {
  Parameters old;
  try {
    old = read_case_text(stored, "the stored resolved case", schema);
  } catch (const InputError& e) {
    if (why) *why = e.what();
    return false;
  }
  // Compared value by value, not as text: the doc comments that to_toml writes, and keys
  // added to the schema since (which take their defaults in both), do not make two runs
  // different.
  std::map<std::string, const ParamValue*> a, b;
  for (const auto& [k, v] : old.values()) a[k] = &v;
  for (const auto& [k, v] : current.values()) b[k] = &v;
  for (const auto& [k, v] : b) {
    const auto it = a.find(k);
    if (it == a.end()) {
      if (why) *why = "the stored case does not set '" + k + "'";
      return false;
    }
    if (*it->second != *v) {
      if (why) *why = "'" + k + "' is " + toml_value(*it->second) + " there and " + toml_value(*v) + " here";
      return false;
    }
  }
  for (const auto& [k, v] : a) {
    if (!b.contains(k)) {
      if (why) *why = "the stored case sets '" + k + "', which does not apply here";
      return false;
    }
  }
  return true;
}

}  // namespace isph::io
