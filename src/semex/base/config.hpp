#pragma once
// Every module's `...Config` struct lists its fields once, in a `VisitConfig(config, visitor)`
// overload: the same list loads the struct from YAML (io/config_yaml), prints it
// (`semex config`) and documents it. A visitor is called as
//   visitor(name, field_reference, "documentation with [unit]").
// Nested configs are visited through visitor.Section(name, nested_config).

namespace semex {}  // namespace semex
