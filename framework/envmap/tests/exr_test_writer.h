// prtlab/envmap/tests/exr_test_writer.h — EXR files for the tests, written with OpenEXR's own
// API (independent of the code under test), and byte-level edits that make them malformed.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <half.h>

namespace prt {

using PixelFn = std::function<float(int x, int y, int channel)>;

// Write an EXR with the given channels, pixel type and data window (min corner ox, oy) with
// OpenEXR directly — independent of the code under test. edit_header may add attributes.
inline void write_test_exr(const std::string& path, int w, int h,
                           const std::vector<std::string>& channels, Imf::PixelType type,
                           const PixelFn& value, int ox = 0, int oy = 0,
                           Imf::Compression compression = Imf::ZIP_COMPRESSION,
                           const std::function<void(Imf::Header&)>& edit_header = {}) {
  Imath::Box2i dw(Imath::V2i(ox, oy), Imath::V2i(ox + w - 1, oy + h - 1));
  Imf::Header header(dw, dw);  // display window = data window
  header.compression() = compression;
  if (edit_header) edit_header(header);
  const size_t nc = channels.size();
  std::vector<float> fdata(static_cast<size_t>(w) * h * nc);
  std::vector<half> hdata(fdata.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (size_t c = 0; c < nc; ++c) {
        const size_t i = (static_cast<size_t>(y) * w + x) * nc + c;
        fdata[i] = value(x, y, static_cast<int>(c));
        hdata[i] = half(fdata[i]);
      }
  Imf::FrameBuffer fb;
  const size_t ps = type == Imf::FLOAT ? sizeof(float) : sizeof(half);
  char* base = type == Imf::FLOAT ? reinterpret_cast<char*>(fdata.data())
                                  : reinterpret_cast<char*>(hdata.data());
  for (size_t c = 0; c < nc; ++c) {
    header.channels().insert(channels[c].c_str(), Imf::Channel(type));
    fb.insert(channels[c].c_str(), Imf::Slice::Make(type, base + c * ps, dw, ps * nc, ps * nc * w));
  }
  Imf::OutputFile out(path.c_str(), header);
  out.setFrameBuffer(fb);
  out.writePixels(h);
}

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// Offset of the value of header attribute `name` of type `type` (after its int32 size).
inline size_t attribute_value_offset(const std::string& bytes, const std::string& name,
                                     const std::string& type) {
  const std::string key = name + std::string(1, '\0') + type + std::string(1, '\0');
  const size_t at = bytes.find(key);
  return at == std::string::npos ? std::string::npos : at + key.size() + 4;
}

/// Overwrite a box2i attribute (dataWindow, displayWindow) in place: xmin, ymin, xmax, ymax.
inline void set_box2i(std::string& bytes, const std::string& name, int32_t x0, int32_t y0,
                      int32_t x1, int32_t y1) {
  const size_t at = attribute_value_offset(bytes, name, "box2i");
  const int32_t v[4] = {x0, y0, x1, y1};
  std::memcpy(&bytes[at], v, sizeof v);  // little-endian host, as EXR
}

/// Overwrite the declared byte size of attribute `name` of type `type`.
inline void set_attribute_size(std::string& bytes, const std::string& name, const std::string& type,
                               int32_t size) {
  const size_t at = attribute_value_offset(bytes, name, type) - 4;
  std::memcpy(&bytes[at], &size, 4);
}

}  // namespace prt
