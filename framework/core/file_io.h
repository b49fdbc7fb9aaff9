// prtlab/core/file_io.h — whole-file reads and crash-safe writes, of regular files only.
//
// Reads: only a regular file is read (a symlink is followed to what it names). A directory,
// FIFO, socket or device is refused before a byte is read — a FIFO with no writer would block
// forever, /dev/zero never ends — with InputError(path, "", "is a FIFO (named pipe), not a
// regular file"). The kind is checked with stat() before opening, and again with fstat() on
// the descriptor, which is opened O_NONBLOCK so that even a FIFO swapped in between cannot
// block the open.
//
// Writes: write_file_atomic writes "<path>.tmp.<pid>.<n>" (created exclusively, never through
// a symlink) and renames it over <path>, so an interrupted run never leaves a half-written
// array or image behind: a reader sees the old file or the new one. <path> must be a new path
// or a regular file; a symlink to a regular file is written through (the link stays, the file
// it names is replaced). Anything else — a directory, a device such as /dev/null, a FIFO — is
// refused with an InputError and left as it is: a rename would replace the device node itself.
// A failed write (disk full) removes the temporary file and names the cause. Parent
// directories are created.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace prt {
/// The whole file (see above). InputError(path, "", "cannot open: <strerror>") if it cannot be
/// read, or naming the kind of file if it is not a regular one.
std::string read_file(const std::string& path);
/// The size of a regular file (the same checks and errors as read_file).
uint64_t regular_file_size(const std::string& path);
/// Exactly n bytes at offset into dst (the checks of read_file): for reading a header, then a
/// payload straight into its buffer. InputError(path, "", "truncated: …") if the file ends first.
void read_file_at(const std::string& path, uint64_t offset, void* dst, size_t n);
void write_file_atomic(const std::string& path, const std::string& bytes);
/// InputError(path, "", …) unless path is absent or a regular file (after symlinks): the
/// check write_file_atomic makes, for commands that want to fail before their work.
void check_output_path(const std::string& path);
/// mkdir -p; InputError if a component exists and is not a directory.
void make_directories(const std::string& path);
/// Modification time of a file in nanoseconds (0 if missing): what hot reload compares.
long long file_mtime_ns(const std::string& path);
}  // namespace prt
