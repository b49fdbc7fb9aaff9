// prtlab/image/png_io.h — 8-bit sRGB PNG output (and input, for tests and the grader).
//
// PNGs are display images: write_png applies the tone map of image/tonemap.h (exposure, clamp,
// sRGB OETF). For numbers, write an EXR (image/exr_image.h). stb_image_write and stb_image are
// compiled privately into png_io.cpp (STB_*_STATIC), so they never clash with the copy Debian's
// libstb.so brings in through tinygltf.
#pragma once

#include <string>

#include "image/image.h"

namespace prt {

/// Tone map `linear` with `exposure` stops and write an 8-bit RGB PNG atomically
/// (core/file_io.h). Throws NumericError on NaN/Inf pixels, InputError if the file cannot be
/// written.
void write_png(const std::string& path, const Image& linear, double exposure = 0.0);
/// Write already-encoded 8-bit pixels as they are.
void write_png8(const std::string& path, const Image8& srgb);

/// Read a PNG (any bit depth / channel count stb_image accepts) as 8-bit RGB, values as stored.
/// InputError(path, "", reason) for a missing or undecodable file.
Image8 read_png(const std::string& path);

}  // namespace prt
