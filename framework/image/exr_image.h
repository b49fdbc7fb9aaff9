// prtlab/image/exr_image.h — linear float RGB images in OpenEXR files, read and written.
//
// Reading goes through Imf::InputFile with FLOAT frame-buffer slices: half and float channels
// both arrive as 32-bit float, and a float 1e6 stays 1e6. (Imf::RgbaInputFile converts to
// half, whose largest finite value is 65504: a 1e6 sun becomes Inf.) The image is the file's
// data window; the slices are addressed with the data window's min corner as origin, so files
// whose data window does not start at (0, 0) read correctly. The display window is ignored.
// Channels: R, G, B (A and any others ignored), or Y alone (grey, copied to R = G = B).
//
// Every failure is an InputError naming the file and, where there is one, the field:
//   "sky.exr: channel B: missing (file has channels: G, R)"
//   "sky.jpg: not an OpenEXR file (no EXR magic number)"
//   "sky.exr: pixel data: truncated or corrupt (...)"
// Values are returned as stored — NaN, Inf and negatives included; validating them is the
// caller's business (envmap/exr_io.h does it for environment maps).
#pragma once

#include <string>

#include "image/image.h"

namespace prt {

struct ExrReadInfo {
  std::string channels;    ///< the channels read, e.g. "RGB" or "Y"
  bool had_half = false;   ///< any channel stored as HALF
  int data_min_x = 0, data_min_y = 0;  ///< the data window's min corner
};

/// The file's data window as linear RGB. info (optional) tells what was in the file.
Image read_exr(const std::string& path, ExrReadInfo* info = nullptr);

/// Write a float RGB EXR (ZIP compression, lossless) atomically (core/file_io.h).
/// Values are written as they are: NaN/Inf are the caller's to reject.
void write_exr(const std::string& path, const Image& linear);

}  // namespace prt
