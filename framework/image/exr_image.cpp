// EXR read and write (image/exr_image.h).
// Long on purpose: read_exr checks the header and the chunk table with OpenEXRCore before it
// allocates, then decodes; each check sits beside the allocation it guards, so the reader is
// one piece (a file of its own for the helpers would be used by nothing else).
#include "image/exr_image.h"

#include <algorithm>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfInputPart.h>
#include <ImfMultiPartInputFile.h>
#include <ImfOutputFile.h>
#include <ImfVersion.h>
#include <openexr.h>

#include "core/error.h"
#include "core/file_io.h"
#include "core/limits.h"

namespace prt {

namespace {

// Writing goes through Imf::OutputFile into memory, then write_file_atomic.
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

// Imf::InputFile over the bytes already read (the DWAA/DWAB path, see exr_image.h).
class MemoryIStream : public Imf::IStream {
 public:
  MemoryIStream(const std::string& bytes, const std::string& name)
      : Imf::IStream(name.c_str()), bytes_(bytes) {}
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

/// Decode all pixels with Imf::InputFile into img (float RGB) or grey (float Y), the data
/// window's min corner as origin. Only for codecs OpenEXRCore 3.1 cannot decode.
void imf_decode(const std::string& path, const std::string& bytes, int part,
                const std::vector<std::string>& names, Image& img, std::vector<float>& grey) {
  try {
    MemoryIStream stream(bytes, path);
    Imf::MultiPartInputFile parts(stream);  // a single-part file is its part 0
    Imf::InputPart file(parts, part);
    const Imath::Box2i dw = file.header().dataWindow();
    const size_t w = size_t(img.width);
    Imf::FrameBuffer fb;
    if (grey.empty()) {
      const size_t xs = 3 * sizeof(float), ys = xs * w;
      for (int c = 0; c < 3; ++c)
        fb.insert(names[c].c_str(), Imf::Slice::Make(Imf::FLOAT, img.rgb.data() + c, dw, xs, ys));
    } else {
      fb.insert("Y",
                Imf::Slice::Make(Imf::FLOAT, grey.data(), dw, sizeof(float), sizeof(float) * w));
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
  } catch (const std::exception& e) {
    throw InputError(path, "pixel data", std::string("truncated or corrupt (") + e.what() + ")");
  }
}

// ---- reading through OpenEXRCore (see exr_image.h for why not Imf::InputFile) -------------

struct CoreStream {
  const std::string* bytes;
  std::string error;  ///< the library's last message
};

int64_t core_read(exr_const_context_t, void* user, void* buffer, uint64_t size, uint64_t offset,
                  exr_stream_error_func_ptr_t) {
  const std::string& b = *static_cast<CoreStream*>(user)->bytes;
  if (offset >= b.size()) return 0;
  const uint64_t n = std::min<uint64_t>(size, b.size() - offset);
  std::memcpy(buffer, b.data() + offset, n);
  return static_cast<int64_t>(n);
}

int64_t core_size(exr_const_context_t, void* user) {
  return static_cast<int64_t>(static_cast<CoreStream*>(user)->bytes->size());
}

void core_error(exr_const_context_t ctxt, exr_result_t, const char* msg) {
  void* user = nullptr;
  if (exr_get_user_data(ctxt, &user) == EXR_ERR_SUCCESS && user)
    static_cast<CoreStream*>(user)->error = msg ? msg : "";
}

/// One open file and its decoder, released on every path out.
class CoreFile {
 public:
  CoreFile(const std::string& path, const std::string& bytes) : path_(path) {
    stream_.bytes = &bytes;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.user_data = &stream_;
    init.read_fn = core_read;
    init.size_fn = core_size;  // lets the header parser check every attribute size
    init.error_handler_fn = core_error;
    // A broken chunk table is an error, not something to rebuild by scanning the file.
    init.flags = EXR_CONTEXT_FLAG_DISABLE_CHUNK_RECONSTRUCTION | EXR_CONTEXT_FLAG_STRICT_HEADER;
    const exr_result_t rv = exr_start_read(&ctxt_, path.c_str(), &init);
    if (rv != EXR_ERR_SUCCESS) {
      ctxt_ = nullptr;
      throw InputError(path, "header", "unreadable OpenEXR header: " + message(rv));
    }
  }
  ~CoreFile() {
    if (decoder_live_) exr_decoding_destroy(ctxt_, &decoder_);
    if (ctxt_) exr_finish(&ctxt_);
  }
  CoreFile(const CoreFile&) = delete;
  CoreFile& operator=(const CoreFile&) = delete;

  exr_context_t ctx() const { return ctxt_; }
  /// The part decode() reads (choose_part's).
  void set_part(int part) { part_ = part; }
  /// The library's message for rv (its own detailed one when it gave one), then forgotten.
  std::string message(exr_result_t rv) {
    std::string m = stream_.error.empty() ? exr_get_default_error_message(rv) : stream_.error;
    stream_.error.clear();
    return m + " (" + exr_get_error_code_as_string(rv) + ")";
  }
  void check(exr_result_t rv, const std::string& field, const std::string& what) {
    if (rv != EXR_ERR_SUCCESS) throw InputError(path_, field, what + ": " + message(rv));
    stream_.error.clear();  // a warning that did not fail the call
  }
  /// Decode one chunk with the channel pointers set by `bind` (called after (re)initialising).
  template <typename Bind>
  void decode(const exr_chunk_info_t& chunk, const std::string& field, Bind&& bind) {
    exr_result_t rv = decoder_live_ ? exr_decoding_update(ctxt_, part_, &chunk, &decoder_)
                                    : exr_decoding_initialize(ctxt_, part_, &chunk, &decoder_);
    check(rv, field, "cannot decode");
    if (!decoder_live_) decoder_live_ = true;
    bind(decoder_);  // the routines depend on the bound pointers: choose them per chunk
    check(exr_decoding_choose_default_routines(ctxt_, part_, &decoder_), field, "cannot decode");
    check(exr_decoding_run(ctxt_, part_, &decoder_), field, "truncated or corrupt");
  }

 private:
  const std::string& path_;
  CoreStream stream_;
  exr_context_t ctxt_ = nullptr;
  exr_decode_pipeline_t decoder_ = EXR_DECODE_PIPELINE_INITIALIZER;
  bool decoder_live_ = false;
  int part_ = 0;
};

/// How many times its stored size one chunk can expand to under each codec (exr_image.h).
uint64_t max_expansion(exr_compression_t c) {
  switch (c) {
    case EXR_COMPRESSION_NONE:
      return 1;
    case EXR_COMPRESSION_RLE:
      return 128;
    case EXR_COMPRESSION_ZIPS:
    case EXR_COMPRESSION_ZIP:
      return 1032;
    case EXR_COMPRESSION_PIZ:
      return 1024;
    case EXR_COMPRESSION_PXR24:
      return 1400;
    case EXR_COMPRESSION_B44:
    case EXR_COMPRESSION_B44A:
      return 16;
    case EXR_COMPRESSION_DWAA:
    case EXR_COMPRESSION_DWAB:
      return uint64_t(1) << 17;
    default:
      return 1;
  }
}

const char* compression_name(exr_compression_t c) {
  static const char* names[] = {"NONE",  "RLE", "ZIPS", "ZIP",  "PIZ",
                                "PXR24", "B44", "B44A", "DWAA", "DWAB"};
  return c >= 0 && c < EXR_COMPRESSION_LAST_TYPE ? names[c] : "unknown";
}

std::string channel_names(const exr_attr_chlist_t* channels) {
  std::vector<std::string> names;
  for (int i = 0; i < channels->num_channels; ++i)
    names.emplace_back(channels->entries[i].name.str);
  std::sort(names.begin(), names.end());
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

const exr_attr_chlist_entry_t* find_channel(const exr_attr_chlist_t* channels, const char* name) {
  for (int i = 0; i < channels->num_channels; ++i)
    if (std::strcmp(channels->entries[i].name.str, name) == 0) return &channels->entries[i];
  return nullptr;
}

/// R, G and B, or Y alone: the channels read_exr can read.
bool readable_channels(const exr_attr_chlist_t* ch) {
  const bool rgb = find_channel(ch, "R") && find_channel(ch, "G") && find_channel(ch, "B");
  const bool any = find_channel(ch, "R") || find_channel(ch, "G") || find_channel(ch, "B");
  return rgb || (!any && find_channel(ch, "Y"));
}

/// The part to read: 0 in a single-part file (whose missing channels read_exr names). A
/// multi-part file (EXR 2.0: render passes, stereo views) is read when exactly one part has
/// readable channels; with none or several the error lists every part, since reading part 0
/// regardless gave "channel R: missing (file has channels: Z)" for a file whose part 1 was RGB.
int choose_part(CoreFile& file, const std::string& path) {
  int count = 0;
  file.check(exr_get_count(file.ctx(), &count), "parts", "unreadable");
  if (count <= 1) return 0;
  std::string listing;
  std::vector<int> readable;
  for (int p = 0; p < count; ++p) {
    const char* name = nullptr;
    const exr_attr_chlist_t* ch = nullptr;
    file.check(exr_get_name(file.ctx(), p, &name), "part " + std::to_string(p), "unreadable");
    file.check(exr_get_channels(file.ctx(), p, &ch), "part " + std::to_string(p) + " channels",
               "unreadable");
    listing += (p ? "; " : "") + std::to_string(p) + " \"" + (name ? name : "") +
               "\": " + channel_names(ch);
    if (readable_channels(ch)) readable.push_back(p);
  }
  if (readable.size() == 1) return readable[0];
  const std::string parts =
      "multi-part file (" + std::to_string(count) + " parts: " + listing + "): ";
  if (readable.empty())
    throw InputError(path, "parts", parts + "no part has channels R, G, B (or Y alone)");
  throw InputError(path, "parts",
                   parts + std::to_string(readable.size()) +
                       " parts have R, G, B (or Y): which one is the environment map is "
                       "ambiguous; save that part alone (exrmultipart -separate)");
}

/// "line 17" / "tile (2, 3)": where a chunk sits, for messages.
std::string chunk_field(const exr_chunk_info_t& c, bool tiled) {
  return tiled ? "pixel data, tile (" + std::to_string(c.start_x) + ", " +
                     std::to_string(c.start_y) + ")"
               : "pixel data, line " + std::to_string(c.start_y);
}

}  // namespace

Image read_exr(const std::string& path, ExrReadInfo* info) {
  const std::string bytes = read_file(path);  // InputError if missing, unreadable or not a file
  if (bytes.size() < 4 || !Imf::isImfMagic(bytes.data()))
    throw InputError(path, "", "not an OpenEXR file (no EXR magic number)");
  CoreFile file(path, bytes);
  exr_context_t ctx = file.ctx();
  const int part = choose_part(file, path);
  file.set_part(part);

  exr_storage_t storage;
  file.check(exr_get_storage(ctx, part, &storage), "type", "unreadable");
  if (storage != EXR_STORAGE_SCANLINE && storage != EXR_STORAGE_TILED)
    throw InputError(path, "type",
                     "deep images are not supported (expected a flat scanline or "
                     "tiled image)");
  const bool tiled = storage == EXR_STORAGE_TILED;
  const exr_attr_chlist_t* channels = nullptr;
  file.check(exr_get_channels(ctx, part, &channels), "channels", "unreadable");
  const bool has_r = find_channel(channels, "R"), has_g = find_channel(channels, "G"),
             has_b = find_channel(channels, "B"), has_y = find_channel(channels, "Y");
  std::vector<std::string> read_names;
  if (has_r || has_g || has_b || !has_y) {
    for (const char* c : {"R", "G", "B"})
      if (!find_channel(channels, c))
        throw InputError(path, std::string("channel ") + c,
                         "missing (file has channels: " + channel_names(channels) + ")");
    read_names = {"R", "G", "B"};
  } else {
    if (find_channel(channels, "RY") || find_channel(channels, "BY"))
      throw InputError(path, "channels",
                       "luminance/chroma (Y, RY, BY) files are not supported; "
                       "convert to RGB");
    read_names = {"Y"};
  }
  bool had_half = false;
  for (const auto& n : read_names) {
    const exr_attr_chlist_entry_t* ch = find_channel(channels, n.c_str());
    if (ch->x_sampling != 1 || ch->y_sampling != 1)
      throw InputError(path, "channel " + n, "subsampled channels are not supported");
    if (ch->pixel_type == EXR_PIXEL_UINT)
      throw InputError(path, "channel " + n, "integer (UINT) channel, expected HALF or FLOAT");
    had_half = had_half || ch->pixel_type == EXR_PIXEL_HALF;
  }

  // Sizes before any allocation: the data window against the pixel limit, then every chunk's
  // claimed (decompressed) size against the bytes the file stores for it.
  exr_attr_box2i_t dw;
  file.check(exr_get_data_window(ctx, part, &dw), "dataWindow", "unreadable");
  const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
  if (w <= 0 || h <= 0)
    throw InputError(path, "dataWindow",
                     "empty or inverted: " + std::to_string(w) + " x " + std::to_string(h));
  if (uint64_t(w) * uint64_t(h) > limit_value(Limit::ImagePixels))
    throw InputError(path, "dataWindow",
                     std::to_string(w) + " x " + std::to_string(h) + " pixels; " +
                         limit_note(Limit::ImagePixels));
  exr_compression_t compression;
  file.check(exr_get_compression(ctx, part, &compression), "compression", "unreadable");
  // The offset table has one 8-byte entry per chunk: a file cannot hold more chunks than that
  // (a 1 x 2^27 window of 1-line chunks would otherwise list 134M of them here).
  int32_t chunk_count = 0;
  file.check(exr_get_chunk_count(ctx, part, &chunk_count), "chunkCount", "unreadable");
  if (chunk_count <= 0 || uint64_t(chunk_count) * 8 > bytes.size())
    throw InputError(path, "dataWindow",
                     std::to_string(w) + " x " + std::to_string(h) + " pixels make " +
                         std::to_string(chunk_count) + " chunks, whose offset table alone needs " +
                         std::to_string(8 * int64_t(chunk_count)) + " bytes; the file has " +
                         std::to_string(bytes.size()));
  std::vector<exr_chunk_info_t> chunks;
  chunks.reserve(size_t(chunk_count));
  int32_t tile_w = 0, tile_h = 0;
  if (tiled) {
    int32_t tw = 0, th = 0, lw = 0, lh = 0;
    file.check(exr_get_tile_sizes(ctx, part, 0, 0, &tw, &th), "tiles", "unreadable");
    file.check(exr_get_level_sizes(ctx, part, 0, 0, &lw, &lh), "tiles", "unreadable");
    if (tw <= 0 || th <= 0) throw InputError(path, "tiles", "tile size must be positive");
    if (lw != w || lh != h)
      throw InputError(path, "tiles",
                       "level 0 is " + std::to_string(lw) + " x " + std::to_string(lh) +
                           ", the dataWindow " + std::to_string(w) + " x " + std::to_string(h));
    tile_w = tw;
    tile_h = th;
    for (int32_t ty = 0; ty < (lh + th - 1) / th; ++ty)
      for (int32_t tx = 0; tx < (lw + tw - 1) / tw; ++tx) {
        exr_chunk_info_t c;
        file.check(exr_read_tile_chunk_info(ctx, part, tx, ty, 0, 0, &c),
                   "pixel data, tile (" + std::to_string(tx) + ", " + std::to_string(ty) + ")",
                   "missing or corrupt chunk");
        if (c.start_x != tx || c.start_y != ty || int64_t(tx) * tw + c.width > w ||
            int64_t(ty) * th + c.height > h)
          throw InputError(path, "tiles",
                           "tile (" + std::to_string(tx) + ", " + std::to_string(ty) +
                               ") does not fit the image");
        chunks.push_back(c);
      }
  } else {
    int32_t lines = 0;
    file.check(exr_get_scanlines_per_chunk(ctx, part, &lines), "compression", "unreadable");
    for (int64_t y = dw.min.y; y <= dw.max.y; y += lines) {
      exr_chunk_info_t c;
      file.check(exr_read_scanline_chunk_info(ctx, part, int(y), &c),
                 "pixel data, line " + std::to_string(y), "missing or corrupt chunk");
      chunks.push_back(c);
    }
  }
  const uint64_t ratio = max_expansion(compression);
  for (const exr_chunk_info_t& c : chunks) {
    const bool fits =
        c.data_offset <= bytes.size() && c.packed_size <= bytes.size() - c.data_offset;
    const bool plausible = compression == EXR_COMPRESSION_NONE
                               ? c.packed_size == c.unpacked_size
                               : c.unpacked_size <= ratio * c.packed_size + 1024;
    if (!fits || !plausible)
      throw InputError(path, chunk_field(c, tiled),
                       "the chunk stores " + std::to_string(c.packed_size) + " bytes (" +
                           compression_name(compression) + ") for " + std::to_string(c.width) +
                           " x " + std::to_string(c.height) + " pixels that need " +
                           std::to_string(c.unpacked_size) +
                           (fits ? "" : ", past the end of the file") +
                           ": the dataWindow claims more pixels than the file holds");
  }

  // Decode every chunk straight into the image (float RGB, or Y then copied to RGB).
  Image img(static_cast<int>(w), static_cast<int>(h));
  std::vector<float> grey(read_names.size() == 1 ? size_t(w * h) : 0);
  const bool dwa = compression == EXR_COMPRESSION_DWAA || compression == EXR_COMPRESSION_DWAB;
  if (dwa) {
    // A texel Imf leaves unwritten stays NaN, which validation refuses, instead of 0.
    std::fill(img.rgb.begin(), img.rgb.end(), std::numeric_limits<float>::quiet_NaN());
    std::fill(grey.begin(), grey.end(), std::numeric_limits<float>::quiet_NaN());
    imf_decode(path, bytes, part, read_names, img, grey);
  }
  for (const exr_chunk_info_t& c : chunks) {
    if (dwa) break;
    file.decode(c, chunk_field(c, tiled), [&](exr_decode_pipeline_t& d) {
      for (int16_t k = 0; k < d.channel_count; ++k) {
        exr_coding_channel_info_t& ch = d.channels[k];
        ch.decode_to_ptr = nullptr;  // channels we do not read are skipped
        // A tile's start is its tile index; a scanline chunk's is in file coordinates.
        const size_t x0 =
            tiled ? size_t(c.start_x) * size_t(tile_w) : size_t(int64_t(c.start_x) - dw.min.x);
        const size_t y0 =
            tiled ? size_t(c.start_y) * size_t(tile_h) : size_t(int64_t(c.start_y) - dw.min.y);
        const size_t first = x0 + y0 * size_t(w);
        int c_index = -1;
        for (size_t r = 0; r < read_names.size(); ++r)
          if (read_names[r] == ch.channel_name) c_index = int(r);
        if (c_index < 0) continue;
        ch.user_data_type = EXR_PIXEL_FLOAT;
        ch.user_bytes_per_element = sizeof(float);
        if (grey.empty()) {
          ch.user_pixel_stride = 3 * sizeof(float);
          ch.user_line_stride = int32_t(3 * sizeof(float) * size_t(w));
          ch.decode_to_ptr =
              reinterpret_cast<uint8_t*>(img.rgb.data() + 3 * first + size_t(c_index));
        } else {
          ch.user_pixel_stride = sizeof(float);
          ch.user_line_stride = int32_t(sizeof(float) * size_t(w));
          ch.decode_to_ptr = reinterpret_cast<uint8_t*>(grey.data() + first);
        }
      }
    });
  }
  for (size_t i = 0; i < grey.size(); ++i)
    img.rgb[3 * i] = img.rgb[3 * i + 1] = img.rgb[3 * i + 2] = grey[i];
  if (info) {
    info->channels.clear();
    for (const auto& n : read_names) info->channels += n;
    info->had_half = had_half;
    info->data_min_x = dw.min.x;
    info->data_min_y = dw.min.y;
    info->part = part;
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
