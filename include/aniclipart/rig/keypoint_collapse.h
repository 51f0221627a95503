// Iterative short-edge collapse of a skeleton graph (AniClipart's simplify_by_collapse_short_edges,
// reference-implementation.md §6.1), the paper's ρ.
#pragma once

#include "aniclipart/rig/outline.h"

namespace aniclipart::rig {

/// Up to `max_rounds` rounds: threshold = rho × mean edge length of the round's snapshot; edges
/// shorter than it are collapsed in sorted (i, j) order, skipping edges already rewired this round.
/// Degree rules (degree before the collapse): junction (≥3) against ≤2 keeps the junction; a
/// terminal (1) against 2 moves to the terminal; (2,2) and (≥3,≥3) meet at the midpoint. An edge
/// joining two terminals (an isolated bone) is never collapsed (the official code raises), so every
/// component with a bone keeps two nodes. Stops early when a round collapses nothing. Nodes not on
/// any edge are kept. Returns nodes renumbered 0..N−1 in ascending id order (new nodes get fresh,
/// larger ids), edges sorted. Deterministic.
SkeletonGraph collapse_short_edges(const SkeletonGraph& graph, double rho = 0.75, int max_rounds = 10);

}  // namespace aniclipart::rig
