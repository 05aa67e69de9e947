#pragma once
// What the semex command's exit code says (docs/formats.md, "Exit codes"):
//   0  complete: the command did all it was asked and the result is whole;
//   1  internal error: a bug or an exhausted machine (no message names an input);
//   2  bad input: a file, a setting or an option is wrong; the message names it and nothing
//      was started, or what was started is not kept;
//   3  finished but degraded: every output is written, but the result falls short (an
//      exploration stopped by a budget or a stall, an optimisation that failed or gave no
//      finite result); the reason is printed and recorded in the command's JSON output.

#include <stdexcept>
#include <string>

namespace semex::app {

enum class ExitCode : int { kComplete = 0, kInternalError = 1, kBadInput = 2, kDegraded = 3 };

/// Thrown by a command after it has written all its outputs, when the result is degraded:
/// main() prints the reason and exits with code 3.
class Degraded : public std::runtime_error {
 public:
  explicit Degraded(const std::string& reason) : std::runtime_error(reason) {}
};

}  // namespace semex::app
