#include "apps/semex/run_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "apps/semex/cli_util.hpp"
#include "semex/base/error.hpp"

namespace semex::app {
namespace fs = std::filesystem;
namespace {

constexpr const char* kPartial = ".partial-";
constexpr const char* kOld = ".old-";

// Whether a process of this id is running (a staging folder of a live run is not stale).
bool ProcessAlive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

// Removes the staging and swapped-out folders ".NAME.partial-PID" / ".NAME.old-PID" beside
// `target` whose process is gone.
void RemoveStale(const fs::path& target) {
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = "." + target.filename().string();
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    for (const char* kind : {kPartial, kOld}) {
      const std::string head = prefix + kind;
      if (name.compare(0, head.size(), head) != 0) continue;
      char* end = nullptr;
      const long pid = std::strtol(name.c_str() + head.size(), &end, 10);
      if (end == nullptr || *end != '\0' || ProcessAlive(pid)) continue;
      std::error_code rm;
      // An old run moved aside by a run killed before the new one took its place is put back.
      if (std::string(kind) == kOld && !fs::exists(target, rm)) {
        fs::rename(e.path(), target, rm);
        if (!rm) continue;
      }
      fs::remove_all(e.path(), rm);
    }
  }
}

}  // namespace

RunFolder::RunFolder(const std::string& target, const std::string& option) : option_(option) {
  if (target.empty()) throw Error("", option, "an empty path");
  fs::path t = fs::path(target);
  while (!t.empty() && t.filename().empty()) t = t.parent_path();  // "out/" -> "out"
  if (t.empty() || t.filename() == "." || t.filename() == "..") throw Error("", option, "'" + target + "' does not name a folder of its own");
  std::error_code ec;
  if (fs::exists(t, ec) && !fs::is_directory(t, ec)) throw Error("", option, "'" + target + "' exists and is not a folder");
  target_ = t.string();
  const fs::path parent = t.parent_path().empty() ? fs::path(".") : t.parent_path();
  CheckWritableDirectory(parent.string(), option);
  RemoveStale(t);
  staging_ = (parent / ("." + t.filename().string() + kPartial + std::to_string(::getpid()))).string();
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec) {
    throw Error("", option, "cannot make the staging folder '" + staging_ + "'" + (ec ? ": " + ec.message() : std::string()));
  }
}

RunFolder::~RunFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void RunFolder::Commit() {
  if (committed_) return;
  std::error_code ec;
  if (!fs::exists(target_, ec)) {
    // Nothing to replace: a plain rename, which fails rather than replace a folder another
    // process made meanwhile.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_NOREPLACE) == 0) {
      committed_ = true;
      return;
    }
    if (errno != EEXIST && errno != EINVAL && errno != ENOSYS) {
      throw Error("", option_, "cannot move the finished run into '" + target_ + "': " + std::strerror(errno));
    }
  }
  // Swap the new run and the old one in one step, then remove the old.
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
    committed_ = true;
    fs::remove_all(staging_, ec);
    return;
  }
  if (errno != EINVAL && errno != ENOSYS) {
    throw Error("", option_, "cannot put the finished run in place of '" + target_ + "': " + std::strerror(errno));
  }
  // A file system without RENAME_EXCHANGE: the old run is moved aside first. A kill between
  // the two renames leaves it as ".NAME.old-PID" beside the target (reported here), never
  // mixed with the new one.
  const fs::path t(target_);
  const std::string old = ((t.parent_path().empty() ? fs::path(".") : t.parent_path()) / ("." + t.filename().string() + kOld + std::to_string(::getpid()))).string();
  fs::rename(target_, old, ec);
  if (ec) throw Error("", option_, "cannot move the old run in '" + target_ + "' aside: " + ec.message());
  fs::rename(staging_, target_, ec);
  if (ec) {
    fs::rename(old, target_, ec);
    throw Error("", option_, "cannot move the finished run into '" + target_ + "'");
  }
  committed_ = true;
  fs::remove_all(old, ec);
}

}  // namespace semex::app
