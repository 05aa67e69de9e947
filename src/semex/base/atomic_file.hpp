#pragma once
// Atomic file writing: content goes to a temporary file beside the target, then a rename
// replaces the target, so a reader never sees a half-written file.

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "semex/base/error.hpp"

namespace semex {

/// Throws semex::Error naming the path when writing fails.
inline void WriteFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path, "", "cannot open for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw Error(path, "", "write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw Error(path, "", "cannot replace file: " + ec.message());
  }
}

/// Creates a directory and its parents; throws semex::Error when it cannot.
inline void EnsureDirectory(const std::string& path) {
  if (path.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec || !std::filesystem::is_directory(path)) {
    throw Error(path, "", "cannot create directory" + (ec ? ": " + ec.message() : std::string()));
  }
}

}  // namespace semex
