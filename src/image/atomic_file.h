// Write-to-temporary-then-rename, so readers never see a half-written output file.
#pragma once
#include <functional>
#include <string>

namespace rs {

/// Calls write(tmp_path) with a temporary path in the same directory as path, then renames it
/// over path. On any exception the temporary is removed and the error rethrown as InputError
/// naming path.
void write_atomically(const std::string& path, const std::function<void(const std::string& tmp)>& write);

}  // namespace rs
