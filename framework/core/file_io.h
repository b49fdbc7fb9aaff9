// prtlab/core/file_io.h — whole-file reads and crash-safe writes.
//
// write_file_atomic writes to "<path>.tmp.<pid>" and renames it over <path>, so an interrupted
// run never leaves a half-written array or image behind ("never lost work"): a reader sees the
// old file or the new one. Parent directories are created.
#pragma once

#include <string>

namespace prt {
/// The whole file; InputError(path, "", "cannot open: <strerror>") if it cannot be read.
std::string read_file(const std::string& path);
void write_file_atomic(const std::string& path, const std::string& bytes);
/// mkdir -p; InputError if a component exists and is not a directory.
void make_directories(const std::string& path);
}  // namespace prt
