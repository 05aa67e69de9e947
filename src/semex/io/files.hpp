#pragma once
// Atomic file writing (see semex/base/atomic_file.hpp), under the io namespace.

#include "semex/base/atomic_file.hpp"

namespace semex::io {

using semex::EnsureDirectory;
using semex::WriteFileAtomic;

}  // namespace semex::io
