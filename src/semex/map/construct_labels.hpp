#pragma once
// A construct's label revised in the map as the construct grows: its evidence gathered from
// the map (every classified view of its nodes) and the geometry of its space
// (space_geometry.hpp), the posterior (perception/construct_label.hpp), and the revision
// kept in the construct's label history.

#include "semex/map/hybrid_map.hpp"
#include "semex/perception/construct_label.hpp"

namespace semex::map {

/// Every classified view of construct `construct`'s nodes, with `space` as its geometry.
perception::ConstructEvidence EvidenceOf(const HybridMap& m, int construct, const perception::SpaceCues& space = {});

/// The construct's label from its evidence now (at node `node`): a revision appended to its
/// label history and its label set. True when the label changed. Throws std::invalid_argument
/// for a construct not in the map.
bool ReviseConstructLabel(HybridMap* m, int construct, int node, const perception::SpaceCues& space,
                          const perception::ConstructLabelConfig& config);

/// One construct per space: the construct the robot stays in when it crosses TR `via_tr`,
/// -1 when it enters a new one. An opening wider than any door (`rejoin_wider_than_m`) crossed
/// from a corridor is no transition between places but an alcove, a wide end or a hall open to
/// the corridor: the space behind it is the corridor's, and the TR, with the corridor on both
/// sides, is demoted (TransitionRegion::Demoted).
int ConstructBeyond(const HybridMap& m, int via_tr, const perception::ConstructLabelConfig& config);

}  // namespace semex::map
