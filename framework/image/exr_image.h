// prtlab/image/exr_image.h — linear float RGB images in OpenEXR files, read and written.
//
// Reading: the whole file is read (core/file_io.h: regular files only), then parsed with
// OpenEXRCore, the C library of OpenEXR 3.1, from memory, in three steps:
//   1. The header, strictly (EXR_CONTEXT_FLAG_STRICT_HEADER), with the file size known to the
//      parser, so that an attribute declaring more bytes than the file has (a 469-byte file
//      whose `comment` claims 2³¹ − 1 bytes) is refused before anything is allocated.
//   2. Sizes, before the image is allocated: the data window against Limit::ImagePixels
//      (core/limits.h), then every chunk of the offset table (scanline blocks, or the tiles of
//      level 0) must lie inside the file, and the bytes it stores must be able to hold the
//      pixels the data window gives it: exactly, without compression; at most R times, with
//      R the most a codec can expand — RLE 128, ZIP/ZIPS 1032 (deflate's limit), PIZ 1024,
//      PXR24 1400, B44/B44A 16, DWAA/DWAB 2^17 (one DC value per 8×8 block, itself
//      deflated) — plus 1 KiB. Measured on constant 2048² images, the most any file reached
//      was RLE 61, ZIP 902, PIZ 399, PXR24 1203, B44A 11, DWAB 16744 (whole files, headers
//      included). A 459 KB file claiming 16384² pixels is refused here, in milliseconds.
//   3. Pixels, decoded chunk by chunk into FLOAT (half and float channels both arrive as
//      32-bit float, so a float 1e6 stays 1e6; Imf::RgbaInputFile would round to half, whose
//      largest finite value is 65504). OpenEXRCore checks that every chunk decompresses to
//      exactly the size the header gives it, so a data window wider than the data (a 64-wide
//      image relabelled 128 wide) is an error, never uninitialised or borrowed pixels.
//      OpenEXRCore 3.1 cannot decode DWAA/DWAB (Blender's studio lights use DWAB): those
//      files, after steps 1 and 2, are decoded by Imf::InputFile with the image prefilled
//      with NaN, so that anything it leaves unwritten is refused by the caller's validation.
// The image is the file's data window, addressed with its min corner as origin (files whose
// data window does not start at (0, 0) read correctly). The display window is ignored.
// Channels: R, G, B (A and any others ignored), or Y alone (grey, copied to R = G = B).
// Scanline and tiled (level 0) files are read; deep files are refused. A multi-part file is read
// when exactly one part has those channels (that part); with none or several it is refused,
// every part listed: "sky.exr: parts: multi-part file (2 parts: 0 "depth": Z; 1 "normal": N.X,
// N.Y, N.Z): no part has channels R, G, B (or Y alone)".
//
// Every failure is an InputError naming the file and, where there is one, the field:
//   "sky.exr: channel B: missing (file has channels: G, R)"
//   "sky.jpg: not an OpenEXR file (no EXR magic number)"
//   "sky.exr: pixel data, line 64: truncated or corrupt (...)"
//   "sky.exr: dataWindow: 16384 x 16384 pixels; the limit is 134217728; PRTLAB_MAX_IMAGE_PIXELS
//   raises it"
// Values are returned as stored — NaN, Inf and negatives included; validating them is the
// caller's business (envmap/exr_io.h does it for environment maps).
//
// Writing goes through Imf::OutputFile (float RGB, ZIP) and core/file_io.h's atomic write.
#pragma once

#include <string>

#include "image/image.h"

namespace prt {

struct ExrReadInfo {
  std::string channels;                ///< the channels read, e.g. "RGB" or "Y"
  bool had_half = false;               ///< any channel stored as HALF
  int data_min_x = 0, data_min_y = 0;  ///< the data window's min corner
  int part = 0;                        ///< the part read (multi-part files: see above)
};

/// The file's data window as linear RGB. info (optional) tells what was in the file.
Image read_exr(const std::string& path, ExrReadInfo* info = nullptr);

/// Write a float RGB EXR (ZIP compression, lossless) atomically (core/file_io.h).
/// Values are written as they are: NaN/Inf are the caller's to reject.
void write_exr(const std::string& path, const Image& linear);

}  // namespace prt
