#pragma once
// The built-in worlds, compiled in from data/worlds/*.yaml so the binary is self-contained.

#include <vector>

namespace semex::world {

struct BuiltinWorld {
  const char* name;
  const char* yaml;
};

const std::vector<BuiltinWorld>& BuiltinWorlds();

}  // namespace semex::world
