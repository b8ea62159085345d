// libFuzzer target: any bytes, read as a case file against the real schema. The only
// acceptable failure is isph::InputError; any other exception, crash or sanitizer report
// is a bug. A file that reads also goes through to_toml and back, which must agree.
#include <cstddef>
#include <cstdint>
#include <string>

#include "isph/case/case.hpp"
#include "isph/core/error.hpp"
#include "isph/io/parameters.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto params = isph::io::read_case_text(text, "fuzz.toml", isph::case_schema());
    const auto again = isph::io::read_case_text(isph::io::to_toml(params, isph::case_schema()), "again.toml",
                                                isph::case_schema());
    if (again.values() != params.values()) __builtin_trap();
  } catch (const isph::InputError&) {
    // A clear message for bad input: what the reader must do.
  }
  return 0;
}
