// Whole reads and writes on POSIX file descriptors (pipes between a parent and its worker
// processes, append-only sidecar files): a short transfer or EINTR is continued, never lost.
#pragma once

#include <cstddef>

namespace ebba {

// Writes all n bytes; false on an error or a closed reader.
bool writeAll(int fd, const void* data, std::size_t n);
// Reads exactly n bytes; false on an error or end of file before n bytes.
bool readAll(int fd, void* data, std::size_t n);

}  // namespace ebba
