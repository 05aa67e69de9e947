#pragma once
// Loading and printing `...Config` structs through their VisitConfig() field lists.
// YAML keys equal field names; an unknown key is an error naming the file and key path.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/base/limits.hpp"
#include "semex/base/text_file.hpp"
#include "semex/base/yaml_util.hpp"

namespace semex::io {

class ConfigReader {
 public:
  ConfigReader(YAML::Node node, yaml::Where where) : node_(std::move(node)), where_(std::move(where)) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) where_.Fail("expected a map of settings");
  }

  template <typename T>
  void operator()(const char* name, T& field, const char* /*doc*/, const Range& range = Range{}) {
    known_.insert(name);
    if (!node_ || node_.IsNull()) return;
    const YAML::Node v = node_[name];
    if (!v) return;
    Read(v, where_ / name, &field);
    const std::string why = config_detail::Violation(field, range);
    if (!why.empty()) (where_ / name).Fail(why);
  }

  template <typename C>
  void Section(const char* name, C& section) {
    known_.insert(name);
    if (!node_ || node_.IsNull() || !node_[name]) return;
    ConfigReader sub(node_[name], where_ / name);
    VisitConfig(section, sub);
    sub.Finish();
  }

  /// Rejects keys that no field claimed.
  void Finish() const {
    if (!node_ || node_.IsNull()) return;
    for (const auto& kv : node_) {
      const std::string key = yaml::KeyOf(kv.first, where_);
      if (known_.count(key) == 0) (where_ / key).Fail("unknown setting");
    }
  }

 private:
  static void Read(const YAML::Node& v, const yaml::Where& w, double* out) { *out = yaml::AsDouble(v, w); }
  static void Read(const YAML::Node& v, const yaml::Where& w, int* out) { *out = yaml::AsInt(v, w); }
  static void Read(const YAML::Node& v, const yaml::Where& w, bool* out) { *out = yaml::AsBool(v, w); }
  static void Read(const YAML::Node& v, const yaml::Where& w, std::string* out) { *out = yaml::AsString(v, w); }
  static void Read(const YAML::Node& v, const yaml::Where& w, std::vector<double>* out) {
    *out = yaml::AsDoubles(v, w);
    if (out->empty()) w.Fail("must not be empty");
  }
  template <typename E, typename = std::enable_if_t<std::is_enum_v<E>>>
  static void Read(const YAML::Node& v, const yaml::Where& w, E* out) {
    const std::string name = yaml::AsString(v, w);
    if (!EnumFromName(name, out)) w.Fail("must be " + EnumChoices(*out) + ", not \"" + name + "\"");
  }
  static void Read(const YAML::Node& v, const yaml::Where& w, std::uint64_t* out) {
    *out = yaml::AsUint64(v, w);
  }
  static void Read(const YAML::Node& v, const yaml::Where& w, std::map<std::string, double>* out) {
    if (!v.IsMap()) w.Fail("expected a map of name: number");
    out->clear();
    for (const auto& kv : v) {
      const std::string key = yaml::KeyOf(kv.first, w);
      (*out)[key] = yaml::AsDouble(kv.second, w / key);
    }
  }

  YAML::Node node_;
  yaml::Where where_;
  std::set<std::string> known_;
};

/// Writes settings as commented YAML.
class ConfigPrinter {
 public:
  explicit ConfigPrinter(int indent = 0) : indent_(indent) {}

  template <typename T>
  void operator()(const char* name, T& field, const char* doc, const Range& range = Range{}) {
    std::ostringstream value;
    Format(field, value);
    out_ << std::string(static_cast<size_t>(indent_), ' ') << name << ": " << value.str() << "  # " << doc;
    if constexpr (std::is_enum_v<T>) out_ << " (" << EnumChoices(field) << ")";
    if (!range.Unbounded()) out_ << " (" << range.Describe() << ")";
    out_ << "\n";
  }

  template <typename C>
  void Section(const char* name, C& section) {
    out_ << std::string(static_cast<size_t>(indent_), ' ') << name << ":\n";
    ConfigPrinter sub(indent_ + 2);
    VisitConfig(section, sub);
    out_ << sub.str();
  }

  std::string str() const { return out_.str(); }

 private:
  static void Format(double v, std::ostream& os) { os.precision(10); os << v; }
  static void Format(int v, std::ostream& os) { os << v; }
  static void Format(bool v, std::ostream& os) { os << (v ? "true" : "false"); }
  static void Format(const std::string& v, std::ostream& os) { os << '"' << v << '"'; }
  static void Format(std::uint64_t v, std::ostream& os) { os << v; }
  template <typename E, typename = std::enable_if_t<std::is_enum_v<E>>>
  static void Format(E v, std::ostream& os) {
    os << '"' << EnumName(v) << '"';
  }
  static void Format(const std::vector<double>& v, std::ostream& os) {
    os.precision(10);
    os << "[";
    for (size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
    os << "]";
  }
  static void Format(const std::map<std::string, double>& v, std::ostream& os) {
    os.precision(10);
    os << "{";
    bool first = true;
    for (const auto& [k, x] : v) {
      os << (first ? "" : ", ") << k << ": " << x;
      first = false;
    }
    os << "}";
  }

  int indent_;
  std::ostringstream out_;
};

/// Loads `config` from the YAML text of a config (`source` names it in errors; missing keys
/// keep their defaults).
template <typename C>
void LoadConfigText(const std::string& text, const std::string& source, C* config) {
  const YAML::Node root = yaml::LoadString(text, source);
  ConfigReader reader(root, yaml::Where{source, ""});
  VisitConfig(*config, reader);
  reader.Finish();
}

/// Loads `config` from a YAML file (missing keys keep their defaults), of at most the
/// default limits.max_yaml_kb.
template <typename C>
void LoadConfigFile(const std::string& path, C* config) {
  const InputLimits limits;
  LoadConfigText(ReadTextFile(path, limits.YamlBytes(), LimitName("max_yaml_kb", limits.max_yaml_kb)), path, config);
}

template <typename C>
std::string ConfigToYaml(C config) {
  ConfigPrinter printer;
  VisitConfig(config, printer);
  return printer.str();
}

}  // namespace semex::io
