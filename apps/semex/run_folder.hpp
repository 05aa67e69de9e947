#pragma once
// A command's output folder written as a unit. Everything goes into a staging folder beside
// the target (".NAME.partial-PID"); Commit() swaps it into place with one atomic rename
// (renameat2 RENAME_EXCHANGE), then removes the old run it swapped out. A kill at any moment
// leaves the target as it was (the old complete run, or nothing) or as the new complete run,
// never a mix, and no file of the old run survives a rerun. Staging folders left by a killed
// run are removed by the next run into the same folder.

#include <string>

namespace semex::app {

class RunFolder {
 public:
  /// Makes the staging folder for `target` (given as option `option`, named in errors) and
  /// removes stale ones of processes that are gone. Throws semex::Error when `target` is a
  /// file or its parent cannot be written: before any long work.
  RunFolder(const std::string& target, const std::string& option);
  /// Removes the staging folder unless committed (a command that failed leaves no trace).
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  /// Where the outputs go until Commit().
  const std::string& path() const { return staging_; }
  /// The folder the outputs end up in.
  const std::string& target() const { return target_; }
  /// Puts the staged folder in place of the target, atomically; throws semex::Error when it
  /// cannot.
  void Commit();

 private:
  std::string target_, staging_, option_;
  bool committed_ = false;
};

}  // namespace semex::app
