// The executable identity (core/executable_identity.h) on the identity probes
// (tests/identity_probe.cpp, linked like prtlab by framework/core/CMakeLists.txt): a shader-only
// edit keeps it, a code edit changes it, and only the two named sections are left out.
#include "core/executable_identity.h"

#include <cstdio>
#include <cstring>
#include <string>

#include <elf.h>
#include <gtest/gtest.h>

#include "core/content_hash.h"
#include "core/file_io.h"

namespace prt {
namespace {

constexpr const char* kProbeA = PRTLAB_IDENTITY_PROBE_A;
constexpr const char* kProbeB = PRTLAB_IDENTITY_PROBE_B;
constexpr const char* kProbeC = PRTLAB_IDENTITY_PROBE_C;
constexpr const char* kGlslA = "framework/core/tests/data/identity_probe/a/prt_diffuse.glsl";
constexpr const char* kGlslB = "framework/core/tests/data/identity_probe/b/prt_diffuse.glsl";

#define SKIP_IF_SANITIZED()                                                                     \
  if (PRTLAB_IDENTITY_PROBE_SANITIZED)                                                          \
  GTEST_SKIP() << "ASan's metadata records each probe's source directory (a rebuild of prtlab " \
                  "keeps its own): compared in the plain build only"

struct ProbeRun {
  std::string identity;  // what the probe computes for itself
  std::string glsl;      // the text of its first embedded file
};

ProbeRun run_probe(const char* exe) {
  std::string out;
  FILE* p = ::popen(exe, "r");
  if (!p) return {};
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  EXPECT_EQ(::pclose(p), 0) << exe;
  const size_t nl = out.find('\n');
  if (nl == std::string::npos) return {out, ""};
  return {out.substr(0, nl), out.substr(nl + 1)};
}

std::string plain_hash(const std::string& bytes) { return ContentHash().add(bytes).hex(); }

TEST(ExecutableIdentity, ShaderOnlyRelinkKeepsTheIdentity) {
  SKIP_IF_SANITIZED();
  const std::string a = read_file(kProbeA), b = read_file(kProbeB);
  ASSERT_NE(a, b) << "the probes must differ as files, or this test shows nothing";
  EXPECT_NE(plain_hash(a), plain_hash(b));  // what cache keys were before: every byte
  const ProbeRun ra = run_probe(kProbeA), rb = run_probe(kProbeB);
  EXPECT_EQ(ra.glsl, read_file(kGlslA));  // each embeds its own shader, read back whole
  EXPECT_EQ(rb.glsl, read_file(kGlslB));
  EXPECT_EQ(ra.identity, rb.identity);
  EXPECT_EQ(ra.identity.substr(0, 32), executable_identity_hash(a));
  // Relinking changed those bytes only: zeroing the two sections makes the files equal.
  std::string za = a, zb = b;
  for (std::string* f : {&za, &zb})
    for (const UnhashedRange& r : unhashed_ranges(*f)) std::memset(f->data() + r.offset, 0, r.size);
  EXPECT_TRUE(za == zb);
}

TEST(ExecutableIdentity, CodeEditChangesTheIdentity) {
  SKIP_IF_SANITIZED();
  EXPECT_NE(run_probe(kProbeA).identity, run_probe(kProbeC).identity);
}

TEST(ExecutableIdentity, LeavesOutExactlyTheLessonGlslAndTheBuildId) {
  const std::string a = read_file(kProbeA);
  const std::vector<UnhashedRange> ranges = unhashed_ranges(a);
  const UnhashedRange* glsl = nullptr;
  for (const UnhashedRange& r : ranges) {
    EXPECT_TRUE(r.section == kLessonGlslSection || r.section == ".note.gnu.build-id") << r.section;
    if (r.section == kLessonGlslSection) glsl = &r;
  }
  ASSERT_NE(glsl, nullptr);
  EXPECT_EQ(glsl->size, kLessonGlslBlockSize);  // the size CMake gives prtlab_add_lesson
  EXPECT_NE(a.find(read_file(kGlslA)), std::string::npos);
  const std::string id = executable_identity_hash(a);
  auto flipped = [&](size_t at) {
    std::string f = a;
    f[at] = static_cast<char>(f[at] ^ 0x5a);
    return executable_identity_hash(f);
  };
  EXPECT_EQ(flipped(glsl->offset), id);
  EXPECT_EQ(flipped(glsl->offset + glsl->size - 1), id);
  EXPECT_NE(flipped(glsl->offset - 1), id);  // the bytes around it still count
  EXPECT_NE(flipped(glsl->offset + glsl->size), id);
  EXPECT_NE(flipped(a.size() / 3), id);
}

// The header of the section of `file` that range r covers, nullptr if none.
Elf64_Shdr* section_header(std::string& file, const UnhashedRange& r) {
  Elf64_Ehdr eh;
  std::memcpy(&eh, file.data(), sizeof eh);
  for (size_t i = 0; i < eh.e_shnum; ++i) {
    auto* s = reinterpret_cast<Elf64_Shdr*>(file.data() + eh.e_shoff + i * sizeof(Elf64_Shdr));
    if (s->sh_offset == r.offset && s->sh_size == r.size && s->sh_type != SHT_NOBITS) return s;
  }
  return nullptr;
}

TEST(ExecutableIdentity, NeverLeavesOutCodeWritableDataOrMoreThanItsOwnBytes) {
  std::string a = read_file(kProbeA);
  UnhashedRange glsl;
  for (const UnhashedRange& r : unhashed_ranges(a))
    if (r.section == kLessonGlslSection) glsl = r;
  ASSERT_EQ(glsl.size, kLessonGlslBlockSize);
  for (uint64_t flag : {SHF_EXECINSTR, SHF_WRITE}) {
    std::string f = a;
    Elf64_Shdr* s = section_header(f, glsl);
    ASSERT_NE(s, nullptr);
    s->sh_flags |= flag;
    for (const UnhashedRange& r : unhashed_ranges(f)) EXPECT_NE(r.section, kLessonGlslSection);
  }
  // Something else given either section's name makes it larger: then all of it counts.
  for (const UnhashedRange& left_out : unhashed_ranges(a)) {
    std::string f = a;
    section_header(f, left_out)->sh_size += 8;
    for (const UnhashedRange& r : unhashed_ranges(f)) EXPECT_NE(r.section, left_out.section);
  }
}

TEST(ExecutableIdentity, AnythingButAWellFormedElfIsHashedWhole) {
  EXPECT_TRUE(unhashed_ranges("").empty());
  EXPECT_TRUE(unhashed_ranges("#!/bin/sh\necho not an ELF\n").empty());
  EXPECT_EQ(executable_identity_hash("not an ELF"), plain_hash("not an ELF"));
  const std::string a = read_file(kProbeA);
  // Cut before its section table (at the end of the file): nothing is left out.
  const std::string cut = a.substr(0, a.size() - 64);
  EXPECT_TRUE(unhashed_ranges(cut).empty());
  EXPECT_EQ(executable_identity_hash(cut), plain_hash(cut));
  // A section to leave out said to reach past the end of the file: nothing is left out.
  for (const UnhashedRange& r : unhashed_ranges(a)) {
    std::string f = a;
    section_header(f, r)->sh_size = f.size();
    EXPECT_TRUE(unhashed_ranges(f).empty()) << r.section;
  }
}

}  // namespace
}  // namespace prt
