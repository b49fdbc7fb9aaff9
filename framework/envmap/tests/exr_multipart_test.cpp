// Multi-part OpenEXR files (EXR 2.0: render passes or stereo views, one part each), written
// with OpenEXR's own MultiPartOutputFile. Before: read_exr read part 0 whatever it held, so a
// file whose part 0 was a depth pass failed as "channel R: missing (file has channels: Z)",
// naming neither the parts nor that the RGB part was there. Now the one part with R, G, B (or Y)
// is read; none or several is an InputError that lists every part's name and channels.
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "image/exr_image.h"

namespace prt {
namespace {

struct TestPart {
  std::string name;
  std::vector<std::string> channels;
  float value;  ///< every channel of every pixel (part p's own value, to tell parts apart)
};

/// A w × h multi-part scanline file, FLOAT channels, written with OpenEXR directly.
void write_multipart(const std::string& path, int w, int h, const std::vector<TestPart>& parts) {
  std::vector<Imf::Header> headers;
  for (const TestPart& p : parts) {
    Imf::Header hd(w, h);
    hd.setName(p.name);
    hd.setType(Imf::SCANLINEIMAGE);
    for (const std::string& c : p.channels) hd.channels().insert(c, Imf::Channel(Imf::FLOAT));
    headers.push_back(hd);
  }
  Imf::MultiPartOutputFile file(path.c_str(), headers.data(), int(headers.size()));
  for (size_t i = 0; i < parts.size(); ++i) {
    std::vector<float> data(size_t(w) * size_t(h), parts[i].value);
    Imf::FrameBuffer fb;
    for (const std::string& c : parts[i].channels)
      fb.insert(c, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(data.data()), sizeof(float),
                              sizeof(float) * size_t(w)));
    Imf::OutputPart out(file, int(i));
    out.setFrameBuffer(fb);
    out.writePixels(h);
  }
}

std::string path_of(const std::string& name) {
  return testing::TempDir() + "/prtlab_multipart_" + name + ".exr";
}

InputError failure(const std::string& path) {
  try {
    read_exr(path);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << path << " was read";
  return InputError(path, "", "");
}

TEST(ExrMultiPart, ReadsTheOnlyRgbPartWhereverItIs) {
  const std::string p = path_of("depth_then_rgb");
  write_multipart(p, 8, 4, {{"depth", {"Z"}, 5.0f}, {"beauty", {"B", "G", "R"}, 0.5f}});
  ExrReadInfo info;
  const Image img = read_exr(p, &info);
  EXPECT_EQ(info.part, 1);
  EXPECT_EQ(info.channels, "RGB");
  ASSERT_EQ(img.width, 8);
  for (float v : img.rgb) ASSERT_EQ(v, 0.5f);  // part 1's value, not part 0's 5
}

TEST(ExrMultiPart, NoRgbPartListsEveryPart) {
  const std::string p = path_of("no_rgb");
  write_multipart(p, 4, 4, {{"depth", {"Z"}, 1.0f}, {"normal", {"N.X", "N.Y", "N.Z"}, 0.0f}});
  const InputError e = failure(p);
  EXPECT_EQ(e.file(), p);
  EXPECT_EQ(e.field(), "parts");
  EXPECT_EQ(e.reason(),
            "multi-part file (2 parts: 0 \"depth\": Z; 1 \"normal\": N.X, N.Y, N.Z): no part "
            "has channels R, G, B (or Y alone)");
}

TEST(ExrMultiPart, SeveralRgbPartsAreAmbiguous) {
  const std::string p = path_of("stereo");
  write_multipart(p, 4, 4, {{"left", {"R", "G", "B"}, 1.0f}, {"right", {"R", "G", "B"}, 2.0f}});
  const InputError e = failure(p);
  EXPECT_EQ(e.field(), "parts");
  EXPECT_NE(e.reason().find("0 \"left\": B, G, R; 1 \"right\": B, G, R"), std::string::npos)
      << e.reason();
  EXPECT_NE(e.reason().find("2 parts have R, G, B (or Y)"), std::string::npos) << e.reason();
}

}  // namespace
}  // namespace prt
