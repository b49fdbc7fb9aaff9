#include "core/npy.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "core/error.h"
TEST(Npy, RoundTripF64) {
  std::string p = testing::TempDir() + "/rt.npy";
  double d[6] = {1, 2, 3, 4, 5, 6.5};
  prt::write_npy(p, d, {2, 3});
  auto a = prt::read_npy_checked(p, {2, 3});
  EXPECT_EQ(a.to_f64()[5], 6.5);
  EXPECT_THROW(prt::read_npy_checked(p, {3, -1}), prt::InputError);
}

namespace {
// A v1.0 .npy with this header dict and payload, byte by byte (independent of write_npy).
std::string raw_npy(const std::string& dict, const std::string& payload) {
  std::string h = dict;
  while ((10 + h.size() + 1) % 64) h += ' ';
  h += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += char(h.size() & 0xff);
  out += char(h.size() >> 8);
  return out + h + payload;
}
void write_raw_file(const std::string& p, const std::string& bytes) {
  FILE* f = std::fopen(p.c_str(), "wb");
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}
}  // namespace

// Issue 12: a shape whose element count times 8 wraps to 0 matched an empty payload, and
// sh-eval then allocated N × (L+1)² doubles (bad_alloc, exit 3).
TEST(Npy, ShapeProductThatWrapsIsRefused) {
  const std::string p = testing::TempDir() + "/wrap.npy";
  // 2^61 · 3 · 8 = 3 · 2^64 ≡ 0 (mod 2^64).
  write_raw_file(
      p,
      raw_npy("{'descr': '<f8', 'fortran_order': False, 'shape': (2305843009213693952, 3), }", ""));
  try {
    prt::read_npy(p);
    FAIL() << "accepted";
  } catch (const prt::InputError& e) {
    EXPECT_EQ(e.field(), "shape");
    EXPECT_NE(e.reason().find("more elements than fit in 64 bits"), std::string::npos)
        << e.reason();
  }
  write_raw_file(
      p,
      raw_npy("{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999999, 3), }",
              ""));
  EXPECT_THROW(prt::read_npy(p), prt::InputError);
  // A real large-but-honest shape still needs its bytes.
  write_raw_file(p,
                 raw_npy("{'descr': '<f8', 'fortran_order': False, 'shape': (1000000, 3), }", ""));
  EXPECT_THROW(prt::read_npy(p), prt::InputError);
}

// Issue 12: a light.npy of 1e308 (finite) rendered NaN; the magnitude check names the entry.
TEST(Npy, MagnitudeCheckNamesTheEntry) {
  const std::string p = testing::TempDir() + "/mag.npy";
  double d[6] = {1, 2, 3, 4, 1e308, 6};
  prt::write_npy(p, d, {2, 3});
  try {
    prt::check_npy_magnitude(prt::read_npy(p), p, 1e16);
    FAIL();
  } catch (const prt::InputError& e) {
    EXPECT_EQ(e.field(), "entry (1, 1)");
    EXPECT_EQ(e.reason().rfind("value 1e+308 exceeds 1e+16 in magnitude", 0), 0u) << e.reason();
  }
  d[4] = -1e16;  // the bound itself is allowed
  prt::write_npy(p, d, {2, 3});
  EXPECT_NO_THROW(prt::check_npy_magnitude(prt::read_npy(p), p, 1e16));
}

// The header is parsed as the dict it is (found by feeding the reader garbage): a search for
// "'shape'" found one inside another key's string, the first of a key given twice was taken
// where numpy takes the last, and a dimension "0x1" was read as 0.
TEST(Npy, HeaderIsParsedAsADict) {
  const std::string p = testing::TempDir() + "/header.npy";
  const std::string eight(8, '\0');
  auto reason = [&](const std::string& dict, const std::string& payload) -> std::string {
    write_raw_file(p, raw_npy(dict, payload));
    try {
      prt::read_npy(p);
    } catch (const prt::InputError& e) {
      return e.field() + ": " + e.reason();
    }
    return "accepted";
  };
  EXPECT_EQ(reason("{'descr': '<f8', 'fortran_order': False, 'shape': (1,), }", eight), "accepted");
  EXPECT_EQ(reason("{\"descr\": \"<f8\", \"fortran_order\": False, \"shape\": (1, )}", eight),
            "accepted");
  EXPECT_EQ(reason("{'descr': '<f8', 'fortran_order': False, 'shape': (), }", eight), "accepted");
  EXPECT_NE(
      reason("{'descr': '<f8', 'fortran_order': False, 'shape': (1,), 'shape': (2,), }", eight)
          .find("shape: given twice"),
      std::string::npos);
  EXPECT_NE(reason("{'descr': '<f8', 'x': 'shape: (1,)', 'fortran_order': False, }", eight)
                .find("x: unexpected key"),
            std::string::npos);
  EXPECT_NE(reason("{'descr': '<f8', 'fortran_order': False, 'shape': (0x1,), }", eight)
                .find("shape: bad dimension '0x1'"),
            std::string::npos);
  EXPECT_NE(reason("{'descr': '<f8', 'fortran_order': True, 'shape': (1,), }", eight)
                .find("fortran_order: Fortran-ordered"),
            std::string::npos);
  EXPECT_NE(reason("{'descr': '<f8', 'shape': (1,), }", eight).find("fortran_order: missing"),
            std::string::npos);
  EXPECT_NE(reason("{'descr': '<f8', 'fortran_order': False, 'shape': (1,), } x", eight)
                .find("text after the dict"),
            std::string::npos);
  EXPECT_NE(reason("{'descr': '<f8', 'fortran_order': False, 'shape': (-1,), }", eight)
                .find("bad dimension"),
            std::string::npos);
}

namespace {
// A v2.0 .npy (4-byte header length): headers longer than 64 KiB, which v1.0 cannot hold.
std::string raw_npy_v2(const std::string& dict, size_t pad, const std::string& payload) {
  std::string h = dict + std::string(pad, ' ');
  while ((12 + h.size() + 1) % 64) h += ' ';
  h += '\n';
  std::string out("\x93NUMPY\x02\x00", 8);
  for (int i = 0; i < 4; ++i) out += char((h.size() >> (8 * i)) & 0xff);
  return out + h + payload;
}
}  // namespace

// read_npy_info reads the header alone and checks what read_npy checks: `prtlab info DIR` used
// it to compare headers with meta.json after hashing each file, and read every file twice,
// whole. A header past the first kNpyPrefixBytes is read in full; one past kNpyMaxHeaderBytes
// is refused by name instead of being allocated.
TEST(Npy, TheHeaderAloneIsReadAndCheckedLikeTheWholeFile) {
  const std::string p = testing::TempDir() + "/info.npy";
  const double d[6] = {1, 2, 3, 4, 5, 6};
  prt::write_npy(p, d, {3, 2});
  const prt::NpyInfo i = prt::read_npy_info(p);
  EXPECT_EQ(i.type, prt::NpyType::F64);
  EXPECT_EQ(i.shape, (std::vector<size_t>{3, 2}));
  EXPECT_EQ(i.payload_bytes, 48u);
  EXPECT_EQ(i.data_offset % 64, 0u);  // write_npy pads the header to 64 bytes

  const std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }";
  const std::string two("\x00\x00\x80\x3f\x00\x00\x00\x40", 8);  // 1.0f, 2.0f
  write_raw_file(p, raw_npy_v2(dict, 10000, two));               // past the 4096 bytes read first
  const prt::NpyArray a = prt::read_npy(p);
  EXPECT_EQ(a.to_f32(), (std::vector<float>{1.0f, 2.0f}));
  EXPECT_EQ(prt::read_npy_info(p).shape, (std::vector<size_t>{2}));

  write_raw_file(p, raw_npy(dict, two.substr(0, 6)));  // a truncated payload: both refuse
  for (auto read : {+[](const std::string& q) { prt::read_npy_info(q); },
                    +[](const std::string& q) { prt::read_npy(q); }}) {
    try {
      read(p);
      ADD_FAILURE() << "a truncated payload was accepted";
    } catch (const prt::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("payload has 6 bytes, the shape needs 8"),
                std::string::npos)
          << e.what();
    }
  }

  write_raw_file(p, raw_npy_v2(dict, size_t(2) << 20, two));  // a 2 MiB header
  try {
    prt::read_npy_info(p);
    ADD_FAILURE() << "a 2 MiB header was accepted";
  } catch (const prt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is refused"), std::string::npos) << e.what();
  }
}
