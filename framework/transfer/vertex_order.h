// prtlab/transfer/vertex_order.h — the order in which the transfer solver works through the
// vertices: a spatially coherent one (Morton / Z-order of the positions).
//
// Why (transfer_solver.h, "Vertex order"): a batch of the shadowed pass is 16 vertices traced
// as one stream, and a bounce gathers T^{b−1} at the triangles their rays hit. On a grid mesh
// stored row by row, 16 consecutive vertices are a 1 × 16 strip and a triangle's vertices lie a
// row (hundreds to thousands of rows of T^{b−1}) apart; in Z-order a batch is a compact patch
// (about 4 × 4 on a surface), the next batch is beside it, and nearby vertices' rows are
// nearby in memory. Only the order of work changes, never a value: each vertex's rays, hit
// records and sums are its own (the solver's results are the same bits in any order).
//
// The Morton code [Morton66] of a point: its position in the points' bounding cube (the largest
// extent on every axis, so that cells are cubes) quantised to 2^21 cells an axis, the bits
// interleaved as …z₁y₁x₁z₀y₀x₀ (bit 3i: x's bit i, 3i+1: y's, 3i+2: z's). Sorted by it, the
// corners of a 2 × 2 × 2 grid come out in octant order, x fastest: (0,0,0), (1,0,0), (0,1,0),
// (1,1,0), (0,0,1), … Ties (points in one cell) keep their index order, so the order is a
// function of the positions alone.
//   [Morton66] G. M. Morton, "A computer oriented geodetic data base and a new technique in
//              file sequencing", IBM, 1966.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace prt {

/// Bits per axis of the Morton code: 3 × 21 = 63 bits.
inline constexpr int kMortonBits = 21;

/// The Morton code of the cell (x, y, z), each < 2^kMortonBits.
uint64_t morton_code(uint32_t x, uint32_t y, uint32_t z);

/// A permutation of [0, points.size()): the indices sorted by the Morton code of their points
/// (above), ties by index. A non-finite coordinate counts as the cube's low corner (validated
/// meshes have none).
std::vector<uint32_t> morton_order(const std::vector<glm::vec3>& points);

}  // namespace prt
