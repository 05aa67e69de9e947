#pragma once
// The g2o text format of 2D pose graphs: VERTEX_SE2, EDGE_SE2 (information as its upper
// triangle) and FIX, as g2o and the public benchmark graphs write it (docs/formats.md).

#include <cstdint>
#include <string>

#include "semex/slam/pose_graph.hpp"

namespace semex::io {

/// Reads a g2o 2D graph. When the file has edges but no vertices, the initial guess composes
/// the odometry edges (j = i + 1) from the origin. Throws semex::Error naming the line on
/// malformed input: a field that is missing, not a number or not finite, anything after the
/// last field, a NUL byte, an edge whose error at the initial guess is not finite (a
/// measurement too large to compute with), and a file without vertices and edges.
/// `max_bytes` bounds the file read.
slam::PoseGraph ReadG2o(const std::string& path, std::uint64_t max_bytes = std::uint64_t{64} << 20);
/// The same from text; `name` is the file named in errors.
slam::PoseGraph ParseG2o(const std::string& text, const std::string& name);
/// The graph as g2o text: vertices, a FIX line for the fixed ones, edges (10 digits).
std::string ToG2o(const slam::PoseGraph& graph);

}  // namespace semex::io
