#pragma once
// semex::Error: a problem with a file, a config or other user input. The message names the
// file (and line, key or field) and says what is wrong. Caught only in main().

#include <stdexcept>
#include <string>

namespace semex {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  /// "<file>: <field>: <what>", leaving out the parts that are empty.
  Error(const std::string& file, const std::string& field, const std::string& what)
      : std::runtime_error(Compose(file, field, what)) {}

 private:
  static std::string Compose(const std::string& file, const std::string& field,
                             const std::string& what) {
    std::string m;
    if (!file.empty()) m += file + ": ";
    if (!field.empty()) m += field + ": ";
    return m + what;
  }
};

}  // namespace semex
