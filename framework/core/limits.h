// prtlab/core/limits.h — every size and magnitude prtlab accepts from an input file, in one
// table, so that a size a file declares is checked before anything of that size is allocated.
//
// A file decides sizes: an EXR its data window, a glTF its accessor counts and node tree, an
// OBJ its polygons, a .npy its shape, sh-eval's arguments its output. Each loader checks the
// declared size against what the file actually holds (bytes behind an accessor, chunks behind
// an EXR data window) and against the limits below, and refuses with
//   InputError(file, field, "… exceeds the limit of N …; PRTLAB_MAX_… raises it")
// A limit that a real input could reach has an environment variable that raises it (a positive
// integer; anything else is an InputError naming the variable); the others are fixed because
// nothing legitimate comes near them. docs/cli.md#limits has the same table.
//
// Magnitudes: values read from files must stay far from float's overflow (3.4e38) through the
// sums the pipeline does in float (the renderer's K-term dot products, camera transforms):
//   texels      |x| ≤ 1e15  — the light projected from them is bounded by √(4π)·max|texel|
//                             (Cauchy–Schwarz on ∫|Y_lm| dΩ ≤ √(4π ∫Y_lm² dΩ) = √(4π) ≈ 3.55),
//                             so it stays under the array bound below;
//   arrays      |x| ≤ 1e16  — light × transfer products ≤ 1e32, and sums of up to 10⁴ of them
//                             ≤ 1e36, a factor 340 under float's largest finite value;
//   coordinates |x| ≤ 1e16  — squared in normals and areas: ≤ 1e32.
// Physical data sits many orders below: the brightest real HDR suns are ~1e5–1e9, transfer
// coefficients are O(1), scene coordinates O(1e3).
#pragma once

#include <cstdint>
#include <string>

namespace prt {

/// JSON documents (scenes, glTF) may nest arrays and objects at most this deep. tinygltf 2.7
/// parses recursively and overflows an 8 MiB stack near 20,000 levels; real files use < 20.
constexpr int kMaxJsonDepth = 256;

constexpr double kMaxTexelMagnitude = 1e15;       ///< |texel channel| of an environment map
constexpr double kMaxArrayMagnitude = 1e16;       ///< |value| of light / transfer arrays read
constexpr double kMaxCoordinateMagnitude = 1e16;  ///< |vertex coordinate| of a mesh

/// The limits a real input could reach, each raised by its environment variable.
enum class Limit {
  ImagePixels,   ///< pixels of one EXR image (W·H); 2^27 = 16384 × 8192, 1.5 GiB of float RGB
  MeshVertices,  ///< vertices of one loaded mesh (after glTF instancing) and of one scene; 2^24
  FaceCorners,   ///< corners of one OBJ polygon (triangulation is quadratic in it); 4096
  ArrayBytes,  ///< bytes of an array whose size the arguments decide (sh-eval's N·(L+1)²·8); 1 GiB
};

/// The limit's value: its environment variable when set, else the default above.
/// InputError(variable, "", …) when the variable is not a positive integer.
uint64_t limit_value(Limit limit);

/// For messages: "the limit is 4096; PRTLAB_MAX_FACE_CORNERS raises it".
std::string limit_note(Limit limit);

/// A magnitude bound as written in messages: "1e+16".
std::string format_limit(double bound);

/// The environment variable of a limit, e.g. "PRTLAB_MAX_VERTICES".
const char* limit_variable(Limit limit);

/// InputError(file, field, "<what>: a x b x elem bytes …; the limit is …") when a·b·elem
/// overflows or exceeds Limit::ArrayBytes: the check before allocating an array whose size
/// the input decides (sh-eval's N x (L+1)^2, precompute's samples x coefficients and
/// vertices x samples).
void check_array_bytes(uint64_t a, uint64_t b, uint64_t elem, const std::string& file,
                       const std::string& field, const std::string& what);

/// a · b, or false when it does not fit in 64 bits (sizes declared by files are multiplied
/// this way, never with a wrapping `*`).
bool checked_mul(uint64_t a, uint64_t b, uint64_t* out);

}  // namespace prt
