#pragma once
// Strict YAML reading: every value is checked for type, every map for unknown keys, and every
// error names the file and the key path ("regions[2].label").

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "semex/base/error.hpp"

namespace semex::yaml {

/// Context for error messages: the file and the path of keys to the current node.
struct Where {
  std::string file;
  std::string path;
  Where operator/(const std::string& key) const {
    return {file, path.empty() ? key : path + "." + key};
  }
  Where operator[](size_t i) const { return {file, path + "[" + std::to_string(i) + "]"}; }
  [[noreturn]] void Fail(const std::string& what) const { throw Error(file, path, what); }
};

/// A map key as text; a key that is a list or a map (YAML allows `? [a, b]: 1`) is an error.
inline std::string KeyOf(const YAML::Node& key, const Where& where) {
  if (!key.IsScalar()) where.Fail("a key must be a name, not a list or a map");
  return key.Scalar();
}

inline void CheckKeys(const YAML::Node& node, std::initializer_list<const char*> allowed,
                      const Where& where) {
  if (!node.IsMap()) where.Fail("expected a map");
  for (const auto& kv : node) {
    const std::string key = KeyOf(kv.first, where);
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      (where / key).Fail("unknown key (allowed: " + list + ")");
    }
  }
}

template <typename T>
T As(const YAML::Node& node, const Where& where, const char* type_name) {
  if (!node.IsScalar()) where.Fail(std::string("expected a ") + type_name);
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    where.Fail(std::string("expected a ") + type_name + ", got '" + node.Scalar() + "'");
  }
}

inline double AsDouble(const YAML::Node& node, const Where& where) {
  const double v = As<double>(node, where, "number");
  if (!std::isfinite(v)) where.Fail("must be a finite number");
  return v;
}
inline int AsInt(const YAML::Node& node, const Where& where) { return As<int>(node, where, "integer"); }
inline std::string AsString(const YAML::Node& node, const Where& where) {
  return As<std::string>(node, where, "string");
}
inline std::uint64_t AsUint64(const YAML::Node& node, const Where& where) {
  if (node.IsScalar() && !node.Scalar().empty() && node.Scalar()[0] == '-') where.Fail("must not be negative");
  return As<std::uint64_t>(node, where, "non-negative integer");
}
inline bool AsBool(const YAML::Node& node, const Where& where) { return As<bool>(node, where, "boolean"); }

inline YAML::Node Required(const YAML::Node& node, const char* key, const Where& where) {
  const YAML::Node child = node[key];
  if (!child) (where / key).Fail("required key is missing");
  return child;
}

inline std::vector<double> AsDoubles(const YAML::Node& node, const Where& where,
                                     size_t expected_size = 0) {
  if (!node.IsSequence()) where.Fail("expected a list of numbers");
  if (expected_size != 0 && node.size() != expected_size) {
    where.Fail("expected " + std::to_string(expected_size) + " numbers, got " +
               std::to_string(node.size()));
  }
  std::vector<double> out;
  for (size_t i = 0; i < node.size(); ++i) out.push_back(AsDouble(node[i], where[i]));
  return out;
}

inline Eigen::Vector2d AsPoint(const YAML::Node& node, const Where& where) {
  const std::vector<double> v = AsDoubles(node, where, 2);
  return {v[0], v[1]};
}

inline std::vector<Eigen::Vector2d> AsPoints(const YAML::Node& node, const Where& where) {
  if (!node.IsSequence()) where.Fail("expected a list of [x, y] points");
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < node.size(); ++i) out.push_back(AsPoint(node[i], where[i]));
  return out;
}

/// Parses a whole file, turning yaml-cpp's exceptions into semex::Error with the file name.
inline YAML::Node LoadFile(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(path, "", "cannot open file");
  } catch (const YAML::Exception& e) {
    throw Error(path, "", std::string("not valid YAML: ") + e.what());
  }
}
inline YAML::Node LoadString(const std::string& text, const std::string& name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(name, "", std::string("not valid YAML: ") + e.what());
  }
}

}  // namespace semex::yaml
