#pragma once
// Every module's `...Config` struct lists its fields once, in a `VisitConfig(config, visitor)`
// overload: the same list loads the struct from YAML (io/config_yaml), prints it
// (`semex config`), checks it (CheckConfig below) and documents it. A visitor is called as
//   visitor(name, field_reference, "documentation with [unit]")
//   visitor(name, field_reference, "documentation with [unit]", range)
// where `range` is the interval a numeric setting must lie in (Positive(), NonNegative(),
// Fraction(), AtLeast(x), Between(a, b)): a value outside it is refused when a file is
// loaded, naming the file and the key, and by CheckConfig for a struct filled in code.
// Nested configs are visited through visitor.Section(name, nested_config).

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "semex/base/error.hpp"

namespace semex {

/// The values a numeric setting may take: an interval, closed or open at either end, of
/// finite numbers (a file cannot hold inf or NaN either; a value set in code is held to the
/// same).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  bool Contains(double x) const {
    if (!std::isfinite(x)) return false;
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  bool Unbounded() const { return std::isinf(lo) && lo < 0 && std::isinf(hi) && hi > 0; }
  /// "> 0", ">= 1", "<= 3", "in [0, 1]", "in (0, 3.14159]".
  std::string Describe() const {
    std::ostringstream os;
    os.precision(6);
    const bool has_lo = !(std::isinf(lo) && lo < 0), has_hi = !(std::isinf(hi) && hi > 0);
    if (has_lo && has_hi) {
      os << "in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
    } else if (has_lo) {
      os << (lo_open ? "> " : ">= ") << lo;
    } else if (has_hi) {
      os << (hi_open ? "< " : "<= ") << hi;
    } else {
      os << "a number";
    }
    return os.str();
  }
};

constexpr Range AnyNumber() { return Range{}; }
constexpr Range Positive() { return Range{0.0, std::numeric_limits<double>::infinity(), true, false}; }
constexpr Range NonNegative() { return Range{0.0, std::numeric_limits<double>::infinity(), false, false}; }
constexpr Range AtLeast(double lo) { return Range{lo, std::numeric_limits<double>::infinity(), false, false}; }
constexpr Range Between(double lo, double hi) { return Range{lo, hi, false, false}; }
/// [0, 1]: a fraction or a probability.
constexpr Range Fraction() { return Range{0.0, 1.0, false, false}; }

/// Why `value` is not a value of `range` ("must be > 0, not -1"), or "" when it is.
inline std::string RangeViolation(double value, const Range& range) {
  if (range.Contains(value)) return "";
  std::ostringstream os;
  os.precision(10);
  os << "must be " << range.Describe() << ", not " << value;
  return os.str();
}

/// Modes are enums with names. For an enum E, declare next to it (found by argument-dependent
/// lookup)
///   const std::vector<std::pair<E, const char*>>& EnumNames(E);
/// and the config visitors read, print and check the setting by name; an unknown name is refused
/// naming the allowed ones.
template <typename E, typename = std::enable_if_t<std::is_enum_v<E>>>
const char* EnumName(E e) {
  for (const auto& [value, name] : EnumNames(e)) {
    if (value == e) return name;
  }
  return "?";
}
/// The value named `name`; false when no value has that name.
template <typename E, typename = std::enable_if_t<std::is_enum_v<E>>>
bool EnumFromName(const std::string& name, E* out) {
  for (const auto& [value, n] : EnumNames(*out)) {
    if (name == n) {
      *out = value;
      return true;
    }
  }
  return false;
}
/// "a, b or c": the names an enum setting may take.
template <typename E, typename = std::enable_if_t<std::is_enum_v<E>>>
std::string EnumChoices(E e) {
  const auto& names = EnumNames(e);
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + std::string(names[i].second);
  return out;
}

/// The names an enum setting may take, in order (for a command line's choices).
template <typename E, typename = std::enable_if_t<std::is_enum_v<E>>>
std::vector<std::string> EnumNameList(E e) {
  std::vector<std::string> out;
  for (const auto& [value, name] : EnumNames(e)) out.push_back(name);
  return out;
}

namespace config_detail {

template <typename E, typename = std::enable_if_t<std::is_enum_v<E>>>
std::string Violation(E, const Range&) {
  return "";
}
inline std::string Violation(double v, const Range& r) { return RangeViolation(v, r); }
inline std::string Violation(int v, const Range& r) { return RangeViolation(static_cast<double>(v), r); }
inline std::string Violation(std::uint64_t v, const Range& r) { return RangeViolation(static_cast<double>(v), r); }
inline std::string Violation(bool, const Range&) { return ""; }
inline std::string Violation(const std::string&, const Range&) { return ""; }
inline std::string Violation(const std::vector<double>& v, const Range& r) {
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string why = RangeViolation(v[i], r);
    if (!why.empty()) return "element " + std::to_string(i) + " " + why;
  }
  return "";
}
inline std::string Violation(const std::map<std::string, double>& v, const Range& r) {
  for (const auto& [key, x] : v) {
    const std::string why = RangeViolation(x, r);
    if (!why.empty()) return key + " " + why;
  }
  return "";
}

/// Visits a config and throws semex::Error naming `prefix`.key for the first value outside
/// its range.
class Checker {
 public:
  explicit Checker(std::string prefix) : prefix_(std::move(prefix)) {}

  template <typename T>
  void operator()(const char* name, const T& field, const char* /*doc*/, const Range& range = Range{}) const {
    const std::string why = Violation(field, range);
    if (!why.empty()) throw Error("", Path(name), why);
  }
  template <typename C>
  void Section(const char* name, C& section) const {
    Checker sub(Path(name));
    VisitConfig(section, sub);
  }

 private:
  std::string Path(const char* name) const { return prefix_.empty() ? std::string(name) : prefix_ + "." + name; }
  std::string prefix_;
};

}  // namespace config_detail

/// Throws semex::Error naming `section`.key ("explore.step_m: must be > 0, not -1")
/// unless every setting of `config` lies in the range its VisitConfig gives (and every number
/// is finite). For configs filled in code; a file is checked as it is loaded.
template <typename C>
void CheckConfig(C config, const std::string& section) {
  config_detail::Checker checker(section);
  VisitConfig(config, checker);
}

}  // namespace semex
