#pragma once
// The names of an enumeration's values, written once: the case reader parses them, the
// schema lists them as the allowed values, `isph show` prints them.
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace isph {

template <class T>
struct NamedValue {
  T value;
  std::string name;
  std::string doc{};  ///< what the value means (optional)
};

/// name <-> value for one enumeration (or any type with ==), in the order they are listed.
template <class T>
class NameTable {
 public:
  NameTable(std::initializer_list<NamedValue<T>> entries) : NameTable(std::vector<NamedValue<T>>(entries)) {}
  explicit NameTable(std::vector<NamedValue<T>> entries) : entries_(std::move(entries)) {
    for (std::size_t i = 0; i < entries_.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (entries_[i].name == entries_[j].name || entries_[i].value == entries_[j].value)
          throw std::logic_error("NameTable: '" + entries_[i].name + "' is listed twice");
  }

  /// The value of `name`. The schema has refused any other word before this is asked, so
  /// an unknown name is a programming error (std::logic_error).
  [[nodiscard]] const T& parse(std::string_view name) const {
    for (const auto& e : entries_)
      if (e.name == name) return e.value;
    throw std::logic_error("NameTable: unknown name '" + std::string(name) + "'");
  }

  [[nodiscard]] const std::string& name(const T& value) const {
    for (const auto& e : entries_)
      if (e.value == value) return e.name;
    throw std::logic_error("NameTable: a value without a name");
  }

  [[nodiscard]] std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) out.push_back(e.name);
    return out;
  }

  [[nodiscard]] const std::vector<NamedValue<T>>& entries() const { return entries_; }

 private:
  std::vector<NamedValue<T>> entries_;
};

}  // namespace isph
