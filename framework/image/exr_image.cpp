#include "image/exr_image.h"

#include <algorithm>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfVersion.h>

#include "core/error.h"
#include "core/file_io.h"

namespace prt {

namespace {

// OpenEXR streams over memory: reading goes through core's read_file (one place for "cannot
// open" messages), writing through write_file_atomic.
class MemoryIStream : public Imf::IStream {
 public:
  MemoryIStream(const std::string& bytes, const std::string& name) : Imf::IStream(name.c_str()), bytes_(bytes) {}
  bool read(char c[], int n) override {
    if (n < 0 || pos_ + static_cast<uint64_t>(n) > bytes_.size())
      throw Iex::InputExc("unexpected end of file");
    std::memcpy(c, bytes_.data() + pos_, static_cast<size_t>(n));
    pos_ += static_cast<uint64_t>(n);
    return pos_ < bytes_.size();
  }
  uint64_t tellg() override { return pos_; }
  void seekg(uint64_t pos) override { pos_ = pos; }

 private:
  const std::string& bytes_;
  uint64_t pos_ = 0;
};

class MemoryOStream : public Imf::OStream {
 public:
  MemoryOStream() : Imf::OStream("memory") {}
  void write(const char c[], int n) override {
    const size_t end = static_cast<size_t>(pos_) + static_cast<size_t>(n);
    if (end > bytes_.size()) bytes_.resize(end);
    std::memcpy(&bytes_[static_cast<size_t>(pos_)], c, static_cast<size_t>(n));
    pos_ = end;
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = pos; }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
  uint64_t pos_ = 0;
};

std::string channel_names(const Imf::ChannelList& channels) {
  std::vector<std::string> names;
  for (auto it = channels.begin(); it != channels.end(); ++it) names.emplace_back(it.name());
  std::sort(names.begin(), names.end());
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

}  // namespace

Image read_exr(const std::string& path, ExrReadInfo* info) {
  const std::string bytes = read_file(path);  // InputError if missing or unreadable
  if (bytes.size() < 4 || !Imf::isImfMagic(bytes.data()))
    throw InputError(path, "", "not an OpenEXR file (no EXR magic number)");

  MemoryIStream stream(bytes, path);
  std::unique_ptr<Imf::InputFile> file;
  try {
    file = std::make_unique<Imf::InputFile>(stream);
  } catch (const std::exception& e) {
    throw InputError(path, "header", std::string("unreadable OpenEXR header: ") + e.what());
  }
  const Imf::Header& header = file->header();
  const Imf::ChannelList& channels = header.channels();
  const bool has_r = channels.findChannel("R"), has_g = channels.findChannel("G"),
             has_b = channels.findChannel("B"), has_y = channels.findChannel("Y");
  std::vector<std::string> read_names;
  if (has_r || has_g || has_b || !has_y) {
    for (const char* c : {"R", "G", "B"})
      if (!channels.findChannel(c))
        throw InputError(path, std::string("channel ") + c,
                         "missing (file has channels: " + channel_names(channels) + ")");
    read_names = {"R", "G", "B"};
  } else {
    if (channels.findChannel("RY") || channels.findChannel("BY"))
      throw InputError(path, "channels", "luminance/chroma (Y, RY, BY) files are not supported; "
                                         "convert to RGB");
    read_names = {"Y"};
  }
  bool had_half = false;
  for (const auto& n : read_names) {
    const Imf::Channel* ch = channels.findChannel(n.c_str());
    if (ch->xSampling != 1 || ch->ySampling != 1)
      throw InputError(path, "channel " + n, "subsampled channels are not supported");
    if (ch->type == Imf::UINT) throw InputError(path, "channel " + n, "integer (UINT) channel, expected HALF or FLOAT");
    had_half = had_half || ch->type == Imf::HALF;
  }

  const Imath::Box2i dw = header.dataWindow();
  const int64_t w = static_cast<int64_t>(dw.max.x) - dw.min.x + 1;
  const int64_t h = static_cast<int64_t>(dw.max.y) - dw.min.y + 1;
  constexpr int64_t kMaxPixels = int64_t(1) << 28;  // 268M pixels, 3 GiB of float RGB
  if (w <= 0 || h <= 0 || w * h > kMaxPixels)
    throw InputError(path, "dataWindow", "unsupported size " + std::to_string(w) + " x " + std::to_string(h));

  Image img(static_cast<int>(w), static_cast<int>(h));
  std::vector<float> grey;
  Imf::FrameBuffer fb;
  const size_t xs = 3 * sizeof(float), ys = xs * static_cast<size_t>(w);
  if (read_names.size() == 3) {
    for (int c = 0; c < 3; ++c)
      fb.insert(read_names[c].c_str(), Imf::Slice::Make(Imf::FLOAT, img.rgb.data() + c, dw, xs, ys));
  } else {
    grey.resize(static_cast<size_t>(w * h));
    fb.insert("Y", Imf::Slice::Make(Imf::FLOAT, grey.data(), dw, sizeof(float), sizeof(float) * w));
  }
  try {
    file->setFrameBuffer(fb);
    file->readPixels(dw.min.y, dw.max.y);
  } catch (const std::exception& e) {
    throw InputError(path, "pixel data", std::string("truncated or corrupt (") + e.what() + ")");
  }
  if (!grey.empty())
    for (size_t i = 0; i < grey.size(); ++i) img.rgb[3 * i] = img.rgb[3 * i + 1] = img.rgb[3 * i + 2] = grey[i];
  if (info) {
    info->channels.clear();
    for (const auto& n : read_names) info->channels += n;
    info->had_half = had_half;
    info->data_min_x = dw.min.x;
    info->data_min_y = dw.min.y;
  }
  return img;
}

void write_exr(const std::string& path, const Image& img) {
  PRT_ASSERT(img.rgb.size() == img.pixel_count() * 3, "write_exr: bad image size");
  if (img.width <= 0 || img.height <= 0) throw InputError(path, "", "cannot write an empty EXR");
  MemoryOStream stream;
  try {
    Imf::Header header(img.width, img.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    Imf::FrameBuffer fb;
    const size_t xs = 3 * sizeof(float), ys = xs * static_cast<size_t>(img.width);
    char* base = reinterpret_cast<char*>(const_cast<float*>(img.rgb.data()));
    fb.insert("R", Imf::Slice(Imf::FLOAT, base, xs, ys));
    fb.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), xs, ys));
    fb.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xs, ys));
    Imf::OutputFile out(stream, header);
    out.setFrameBuffer(fb);
    out.writePixels(img.height);
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("OpenEXR encoding failed: ") + e.what());
  }
  write_file_atomic(path, stream.bytes());
}

}  // namespace prt
