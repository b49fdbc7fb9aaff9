// prtlab/core/npy.h — NumPy .npy files (format version 1.0), the arrays on disk between stages.
//
// Written arrays are little-endian, C order, dtype <f2, <f4, <f8, <i4, <u4 or |u1, and load with
// numpy.load unchanged. read_npy accepts versions 1.0–3.0, any of those dtypes, C order only,
// and checks that the payload length matches the shape (the shape's product computed without
// wrapping, so no shape can claim more elements than its bytes hold); every failure is an
// InputError naming the file and the header field ("descr", "fortran_order", "shape"). <f2 is IEEE
// binary16 (NumPy's float16; core/half.h converts, round to nearest even): written from float by
// write_npy_f16, read back exactly by to_f32 / to_f64 (every half is a float).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace prt {

enum class NpyType { F16, F32, F64, I32, U32, U8 };

/// numpy's dtype string for t ("<f4", "|u1", …): the header's 'descr', and meta.json's "dtype".
const char* npy_descr(NpyType t);

struct NpyArray {
  NpyType type = NpyType::F64;
  std::vector<size_t> shape;
  std::vector<uint8_t> bytes;  ///< payload, little-endian, C order

  size_t size() const;  ///< product of shape (1 for a 0-d array)
  /// The values converted to double (any dtype).
  std::vector<double> to_f64() const;
  /// The values converted to float (any dtype).
  std::vector<float> to_f32() const;
  /// The binary16 bits of an F16 array as stored (PRT_ASSERT type == F16), e.g. for a GPU upload.
  std::vector<uint16_t> f16_bits() const;
};

void write_npy(const std::string& path, const float* data, const std::vector<size_t>& shape);
void write_npy(const std::string& path, const double* data, const std::vector<size_t>& shape);
void write_npy(const std::string& path, const int32_t* data, const std::vector<size_t>& shape);
void write_npy(const std::string& path, const uint32_t* data, const std::vector<size_t>& shape);
void write_npy(const std::string& path, const uint8_t* data, const std::vector<size_t>& shape);
/// dtype <f2: each value rounded to the nearest half (ties to even; ±0, subnormals, ±Inf and
/// NaN map to their half counterparts). A finite |x| > 65504 (kHalfMax) would round to Inf or
/// lose its size: InputError(path, "entry i", "… exceeds float16's largest finite value …"),
/// and nothing is written.
void write_npy_f16(const std::string& path, const float* data, const std::vector<size_t>& shape);

/// Bytes of one element of t (2, 4, 8 or 1).
size_t npy_item_size(NpyType t);

/// A .npy file's header: what read_npy checks, without reading the payload.
struct NpyInfo {
  NpyType type = NpyType::F64;
  std::vector<size_t> shape;
  size_t data_offset = 0;    ///< where the payload starts
  size_t payload_bytes = 0;  ///< = the file's size − data_offset (checked)
};
/// Headers are read in a first kNpyPrefixBytes; one longer than kNpyMaxHeaderBytes is refused
/// (numpy's own writer makes < 100 bytes, its reader refuses > 10 000 by default).
constexpr size_t kNpyPrefixBytes = 4096, kNpyMaxHeaderBytes = 1 << 20;
NpyInfo read_npy_info(const std::string& path);
/// The whole array: read_npy_info, then the payload read into `bytes` (in memory once).
NpyArray read_npy(const std::string& path);

/// Every value finite and |x| ≤ bound (core/limits.h: kMaxArrayMagnitude for light and
/// transfer), else InputError(path, "entry (i, j)", "value 1e+39 exceeds 1e+16 …").
void check_npy_magnitude(const NpyArray& a, const std::string& path, double bound);
/// "entry (i, j)": the multi-index of flat element `flat` of an array of this shape.
std::string npy_index(const std::vector<size_t>& shape, size_t flat);

/// read_npy, then check the rank and any fixed dimensions (-1 = any), e.g. {-1, 3} for DIRS.
NpyArray read_npy_checked(const std::string& path, const std::vector<long>& expected_shape);

}  // namespace prt
