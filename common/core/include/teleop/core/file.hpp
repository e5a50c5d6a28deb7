#pragma once
// Writing a whole file so that no reader, crash or power cut ever sees half of it.

#include <string>
#include <string_view>

namespace teleop {

/// Writes `contents` to `path`: into `path`.tmp, fsync(), rename() over `path`, then fsync()
/// of the folder, so that `path` holds either its old contents or all of the new ones, also
/// after a power cut. A SIGINT/SIGTERM meanwhile waits for the file (ShutdownDeferral).
/// @throws teleop::Error naming `path`, the step that failed and why; the temporary file is
/// removed then and `path` is left as it was.
void write_file_atomic(const std::string& path, std::string_view contents);

/// Puts `tmp`, a finished file written by someone else (a child process), into place as
/// write_file_atomic() does: fsync(), rename() over `path`, fsync() of the folder.
/// @throws teleop::Error naming `path`; `tmp` is removed then.
void replace_file_atomic(const std::string& tmp, const std::string& path);

/// Why `path` cannot be opened for reading, in the system's words (strerror: "No such file or
/// directory", "Too many levels of symbolic links", "Permission denied"), for a message after
/// an open failed. Tries the open itself (non-blocking: a FIFO never blocks it) and closes the
/// file at once; "it opens now" when that open succeeds.
std::string open_failure(const std::string& path);

}  // namespace teleop
