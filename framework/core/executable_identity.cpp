#include "core/executable_identity.h"

#include <cstring>

#include <elf.h>

#include "core/content_hash.h"

namespace prt {

namespace {

constexpr std::string_view kBuildIdSection = ".note.gnu.build-id";

// A T read at byte `at` of file, or false if it does not lie inside it.
template <typename T>
bool read_at(std::string_view file, uint64_t at, T* out) {
  if (at > file.size() || file.size() - at < sizeof(T)) return false;
  std::memcpy(out, file.data() + at, sizeof(T));
  return true;
}

// Whether the section holds one GNU build-id note and nothing else.
bool is_build_id_alone(std::string_view file, const Elf64_Shdr& s) {
  Elf64_Nhdr n;
  if (s.sh_type != SHT_NOTE || !read_at(file, s.sh_offset, &n)) return false;
  const uint64_t desc = (uint64_t{n.n_descsz} + 3) / 4 * 4;
  return n.n_namesz == 4 && n.n_type == NT_GNU_BUILD_ID &&
         file.substr(s.sh_offset + sizeof n, 4) == std::string_view("GNU\0", 4) &&
         s.sh_size == sizeof n + 4 + desc;
}

// Whether a section of this name may be left out: the build-id note alone, or the lesson's
// GLSL as plain read-only data (never code, never written at run time) of exactly one block's
// size. Anything else placed in a section of either name (a part's table given the attribute)
// makes it larger, and then none of it is left out.
bool may_leave_out(std::string_view file, std::string_view name, const Elf64_Shdr& s) {
  if (name == kBuildIdSection) return is_build_id_alone(file, s);
  if (name == kLessonGlslSection)
    return s.sh_type == SHT_PROGBITS && (s.sh_flags & (SHF_EXECINSTR | SHF_WRITE)) == 0 &&
           s.sh_size == kLessonGlslBlockSize;
  return false;
}

}  // namespace

std::vector<UnhashedRange> unhashed_ranges(std::string_view file) {
  Elf64_Ehdr eh;
  if (!read_at(file, 0, &eh) || std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0 ||
      eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB ||
      eh.e_shentsize != sizeof(Elf64_Shdr) || eh.e_shnum == 0 || eh.e_shstrndx >= eh.e_shnum)
    return {};
  auto header = [&](uint64_t i, Elf64_Shdr* s) {
    return read_at(file, eh.e_shoff + i * sizeof(Elf64_Shdr), s);
  };
  Elf64_Shdr names;
  if (!header(eh.e_shstrndx, &names) || names.sh_offset > file.size() ||
      names.sh_size > file.size() - names.sh_offset)
    return {};
  const std::string_view strtab = file.substr(names.sh_offset, names.sh_size);
  std::vector<UnhashedRange> out;
  for (uint64_t i = 0; i < eh.e_shnum; ++i) {
    Elf64_Shdr s;
    if (!header(i, &s) || s.sh_name >= strtab.size()) return {};
    const size_t end = strtab.find('\0', s.sh_name);
    if (end == std::string_view::npos) return {};
    const std::string_view name = strtab.substr(s.sh_name, end - s.sh_name);
    if (name != kBuildIdSection && name != kLessonGlslSection) continue;
    if (s.sh_offset > file.size() || s.sh_size > file.size() - s.sh_offset) return {};
    if (!may_leave_out(file, name, s)) continue;
    out.push_back(
        {std::string(name), static_cast<size_t>(s.sh_offset), static_cast<size_t>(s.sh_size)});
  }
  return out;
}

std::string executable_identity_hash(std::string file) {
  for (const UnhashedRange& r : unhashed_ranges(file))
    std::memset(file.data() + r.offset, 0, r.size);
  return ContentHash().add(file).hex();
}

}  // namespace prt
