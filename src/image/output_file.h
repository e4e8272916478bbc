// Writing an output file where a user names it: a regular file through a temporary and a
// rename (readers never see half a file), anything else in place.
#pragma once
#include <functional>
#include <ostream>
#include <string>

namespace rs {

/// Writes an output by calling write(os, seekable):
/// - "-" is standard output (refused when it is a terminal);
/// - a symbolic link is followed and its final target written as below (the link stays);
/// - a regular file, or a path that does not exist yet, is written to a temporary file in the
///   same folder, which then replaces it by a rename (the old file's permissions are kept);
/// - a FIFO, character or block device is written in place, as is /dev/stdout or any other
///   link into /proc/self/fd;
/// - a directory is refused.
/// `seekable` is true only for the temporary file: non-seekable writers (OpenEXR) must buffer.
/// Errors, including the writer's, throw InputError naming path; a temporary is removed.
void write_output(const std::string& path, const std::function<void(std::ostream& os, bool seekable)>& write);

}  // namespace rs
