#include "isph/io/setting.hpp"

#include <cstdlib>
#include <stdexcept>

namespace isph::io {
namespace {

std::string_view trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(' ');
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(' ') - first + 1);
}

[[noreturn]] void bad_range(std::string_view range, const ParamSpec& spec) {
  throw std::logic_error("setting '" + spec.key + "': malformed range '" + std::string(range) + "'");
}

double number(std::string_view text, std::string_view range, const ParamSpec& spec) {
  const std::string s(trimmed(text));
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) bad_range(range, spec);
  return x;
}

}  // namespace

std::string doc_line(const About& about) {
  return about.doc + (about.unit.empty() ? "" : " [" + about.unit + "]") + about.note;
}

void parse_range(std::string_view range, ParamSpec& spec) {
  const std::string_view r = trimmed(range);
  if (r.empty()) return;
  if (r.starts_with(">=") || r.starts_with("<=") || r.starts_with('>') || r.starts_with('<')) {
    const bool inclusive = r.size() > 1 && r[1] == '=';
    const double x = number(r.substr(inclusive ? 2 : 1), range, spec);
    if (r[0] == '>') {
      spec.min = x;
      spec.min_exclusive = !inclusive;
    } else {
      spec.max = x;
      spec.max_exclusive = !inclusive;
    }
    return;
  }
  const auto comma = r.find(',');
  if ((r.front() != '[' && r.front() != '(') || (r.back() != ']' && r.back() != ')') || comma == std::string_view::npos)
    bad_range(range, spec);
  spec.min = number(r.substr(1, comma - 1), range, spec);
  spec.max = number(r.substr(comma + 1, r.size() - comma - 2), range, spec);
  spec.min_exclusive = r.front() == '(';
  spec.max_exclusive = r.back() == ')';
}

}  // namespace isph::io
