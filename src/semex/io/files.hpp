#pragma once
// Atomic file writing: content goes to a temporary file beside the target, then a rename
// replaces the target, so a reader never sees a half-written file.

#include <string>

namespace semex::io {

/// Throws semex::Error naming the path when writing fails.
void WriteFileAtomic(const std::string& path, const std::string& content);
/// Creates a directory and its parents; throws semex::Error when it cannot.
void EnsureDirectory(const std::string& path);

}  // namespace semex::io
