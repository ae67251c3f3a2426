// The engine's arithmetic revision: the bits a trajectory has. Any change
// that alters one bit of any job's trajectory (the order of a force sum, a
// formula rearranged, a new SIMD path that rounds differently) bumps it, on
// purpose and once, in the commit that makes the change, with the golden
// dumps renewed (tests/simd_paths_same_bits.cmake) and the reason in
// CHANGELOG.md. Every path of one revision gives the same bits (scalar, AVX2,
// AVX-512; g++ and clang).
//
// A checkpoint carries the revision that wrote it (engine/checkpoint.hpp) and
// each attempt in the runs table the revision that ran it. A checkpoint of
// another revision is never resumed: the job restarts from step 0 and the
// attempt says why (runner.cpp) — a job is the trajectory of one arithmetic.
// Long studies in flight keep resuming with the binary that started them (a
// copy beside their database: docs/cluster.md), so a revision bump never
// restarts a ten-hour job.
//
// Revision 1: the arithmetic of 2026-12-17 (checkpoints of format 1 and 2,
// which carry no revision, are of it).
// Revision 2 (2026-12-18): a pile whose neighbor grid has more rows than
// layers (wider than it is tall) has its grains sorted in sheets of one y
// instead of layers of one height (cell_grid.hpp, CellOrder), and so other
// force sums' orders. A trajectory whose every build has at least as many
// layers as rows (every committed study's piles, the test suite's golden
// dumps) has revision 1's bits.
#pragma once

#include <cstdint>

namespace granstudy {

inline constexpr std::uint32_t kArithmeticRevision = 2;

}  // namespace granstudy
