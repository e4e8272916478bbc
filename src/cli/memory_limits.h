// Refusing work that cannot fit in memory up front, with a clear message, instead of dying
// to the OOM killer (or std::bad_alloc) half-way through a render.
#pragma once
#include <cstddef>
#include <string>

namespace rs::cli {

/// Bytes this process may still allocate: the smallest of MemAvailable (/proc/meminfo), the
/// cgroup v2 limit minus current usage and the RS_MAX_MEMORY environment variable (bytes or
/// 512M / 8G); SIZE_MAX when none is known.
size_t available_memory();

/// Throws InputError("<what> needs X GiB but only Y GiB of memory is available") when need
/// exceeds available_memory().
void require_memory(size_t need, const std::string& what);

}  // namespace rs::cli
