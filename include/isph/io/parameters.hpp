#pragma once
// Case-file parameters: every setting is declared once, in a Schema, with its type,
// default, allowed range or values and a line of documentation (the deal.II habit).
// A case file (TOML) is read against the schema; anything it does not know, or any
// value out of range, is an InputError whose message names the file, the line, the
// key and what is allowed.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace isph::io {

/// real_rows: an array of rows, each an array of vector_size real numbers
/// ("[[0.0, 1.0], [2.0, 3.0]]"; an empty array is none).
enum class ParamType { real, integer, boolean, string, real_vector, real_rows };

/// One declared setting. Every member has an initializer so that a spec can be
/// written with designated initializers, naming only what it needs, without
/// -Wmissing-field-initializers warnings.
struct ParamSpec {
  std::string key{};           ///< dotted: "section.name" (sections may nest: "a.b.name")
  ParamType type = ParamType::real;
  std::string default_toml{};  ///< the default as a TOML value literal: "1.3", "\"cubic-spline\"", "[0.0, -9.81]", "true"
  std::optional<double> min{};   ///< numeric lower bound (real, integer, each vector component)
  std::optional<double> max{};   ///< numeric upper bound
  bool min_exclusive = false;
  bool max_exclusive = false;
  std::vector<std::string> allowed{};  ///< for strings: the allowed words (empty = any string)
  std::size_t vector_size = 0;         ///< real_vector: required length (0 = any non-empty); real_rows: each row's
  std::string doc{};                   ///< one line, printed as a comment by to_toml
  /// The key applies only when another key has a given value, written "key=value",
  /// e.g. "case.geometry=revolving-tank". Empty: always applies. A file that sets a
  /// key that does not apply is an error naming the condition.
  std::string applies_if{};
  /// No default: the key is resolved only when the case gives it, and its owner keeps its
  /// own value otherwise; `isph show` prints it only then (default_toml stays empty).
  bool optional = false;
};

/// The list of every setting.
class Schema {
 public:
  Schema& add(ParamSpec spec);  ///< throws std::logic_error on a duplicate key or a default that violates its own range
  [[nodiscard]] const ParamSpec* find(std::string_view key) const;  ///< nullptr if unknown
  [[nodiscard]] const std::vector<ParamSpec>& specs() const { return specs_; }

 private:
  std::vector<ParamSpec> specs_;
};

using ParamValue =
    std::variant<double, long long, bool, std::string, std::vector<double>, std::vector<std::vector<double>>>;

/// The resolved value of every applicable setting, with where it came from.
class Parameters {
 public:
  [[nodiscard]] double real(std::string_view key) const;
  [[nodiscard]] long long integer(std::string_view key) const;
  [[nodiscard]] bool boolean(std::string_view key) const;
  [[nodiscard]] const std::string& string(std::string_view key) const;
  [[nodiscard]] const std::vector<double>& reals(std::string_view key) const;
  [[nodiscard]] const std::vector<std::vector<double>>& rows(std::string_view key) const;
  [[nodiscard]] bool has(std::string_view key) const;  ///< false for keys that do not apply
  /// "default", "FILE:LINE" or "--set"
  [[nodiscard]] const std::string& origin(std::string_view key) const;
  /// Name of the file (or built-in case) the parameters were read from.
  [[nodiscard]] const std::string& source() const { return source_; }

  // Used by the reader.
  void set(std::string key, ParamValue value, std::string origin);
  void set_source(std::string s) { source_ = std::move(s); }
  [[nodiscard]] const std::vector<std::pair<std::string, ParamValue>>& values() const { return values_; }

 private:
  const ParamValue& get(std::string_view key) const;  ///< throws std::logic_error for a key never set
  std::vector<std::pair<std::string, ParamValue>> values_;
  std::vector<std::string> origins_;
  std::string source_;
};

/// Reads TOML text against the schema. `source_name` is used in messages (a path, or
/// "built-in case NAME"). `overrides` are "key=value" strings from --set, the value a
/// TOML literal or a bare word for strings (mode=fast is read as "fast"). Defaults
/// fill every applicable key not given but an optional one. Throws isph::InputError.
Parameters read_case_text(std::string_view text, const std::string& source_name, const Schema& schema,
                          const std::vector<std::string>& overrides = {});

/// Reads a case file; a file that cannot be opened is an InputError naming it.
Parameters read_case_file(const std::filesystem::path& path, const Schema& schema,
                          const std::vector<std::string>& overrides = {});

/// The complete resolved case as TOML, every applicable setting present, each
/// preceded by its doc comment (and allowed values/range), grouped in [sections] in
/// schema order. read_case_text(to_toml(p)) gives back p.
std::string to_toml(const Parameters& params, const Schema& schema);

/// Whether `stored`, a resolved case written by an earlier run (its case.toml or its
/// checkpoint's copy), sets every setting as `current` does when read against this schema:
/// keys the schema gained since take their defaults, and doc comments do not count. On a
/// difference `why` (if given) names the first key that differs, or why `stored` cannot be read.
bool same_settings(std::string_view stored, const Parameters& current, const Schema& schema,
                   std::string* why = nullptr);

/// A value as a TOML literal, as to_toml writes it: "1.0", "4", "true", "\"word\"", "[0.0, -9.81]".
std::string toml_value(const ParamValue& value);

/// Levenshtein distance, used to suggest the nearest valid key.
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace isph::io
