#pragma once
// The fuzzing targets: one per reader of outside input. Each takes arbitrary bytes as the
// content of a file and must end either normally or with semex::Error (a clear message
// naming the file and field); any other exception, a crash, a hang or an allocation beyond
// the limits is a bug. The libFuzzer harnesses (fuzz/*_fuzzer.cpp, built with SEMEX_FUZZ)
// and the corpus replay test (tests/fuzz/corpus_replay_test.cpp, every build) call them.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace semex::fuzz {

/// A semex YAML world: parsed and rasterized.
void WorldYaml(const std::uint8_t* data, size_t size);
/// A ROS map_server YAML (with the semantics extension) beside a fixed PGM map and region image.
void RosMapYaml(const std::uint8_t* data, size_t size);
/// A bare map image (PNG, PGM, ...): header check, decoding, thresholds.
void MapImage(const std::uint8_t* data, size_t size);
/// A HouseExpo JSON plan.
void HouseExpo(const std::uint8_t* data, size_t size);
/// A CARMEN log (FLASER, ROBOTLASER1).
void Carmen(const std::uint8_t* data, size_t size);
/// A g2o 2D pose graph: parsed, and small ones optimised (a result must be finite or failed).
void G2o(const std::uint8_t* data, size_t size);
/// A map.json: parsed, written back and parsed again, drawn.
void MapJson(const std::uint8_t* data, size_t size);
/// A place classifier model file (the size and checksum fields are made to match the bytes,
/// so that the fuzzer reaches the header and blocks).
void ModelFile(const std::uint8_t* data, size_t size);
/// A config YAML: loaded over the defaults and checked as `semex config --check` does.
void ConfigYaml(const std::uint8_t* data, size_t size);

struct Target {
  const char* name;
  void (*run)(const std::uint8_t*, size_t);
};
/// Every target, by the name of its corpus folder (tests/fuzz/corpus/<name>/).
const std::vector<Target>& Targets();

}  // namespace semex::fuzz
