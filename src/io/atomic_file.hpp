// Writes a whole file or nothing: the bytes go to a temporary file beside the target,
// which is renamed over it only once everything was written and flushed. A failed write
// (no space, no permission, a missing folder) leaves any previous file intact.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace anthesis::io {

// Thrown with a message that names the file and the reason.
struct IoError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

void write_file_atomically(const std::string& path, std::string_view bytes);

// Reads a whole file; throws IoError naming the file when it cannot.
std::string read_file(const std::string& path);

}  // namespace anthesis::io
