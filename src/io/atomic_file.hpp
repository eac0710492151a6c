// Writes a whole file or nothing: the bytes go to a temporary file beside the target,
// which is renamed over it only once everything was written and flushed. A failed write
// (no space, no permission, a missing folder) leaves any previous file intact and no
// temporary file behind. Every file Anthesis writes goes through here.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace anthesis::io {

// Thrown with a message that names the file and the reason.
struct IoError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// A file being written under a temporary name ("<path>.tmp-<pid>"), streamed in pieces:
// commit() flushes it and renames it over `path`; destroyed uncommitted (a failure, a
// cancel), the temporary file is removed. Every method throws IoError
// "<path>: cannot write: <reason>".
class AtomicFile {
  public:
    explicit AtomicFile(std::string path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    void write(std::string_view bytes);
    void commit();

    const std::string& path() const { return path_; }
    const std::string& temp_path() const { return temp_; }

  private:
    [[noreturn]] void fail(int error);

    std::string path_;
    std::string temp_;
    int fd_ = -1;
};

void write_file_atomically(const std::string& path, std::string_view bytes);

// Reads a whole file; throws IoError naming the file when it cannot.
std::string read_file(const std::string& path);

// A testing aid: makes the writes above fail as write(2) does on a full disk. Once
// `after_bytes` more bytes have been written (by every file together), write(2) writes
// what is left of them and then fails with errno `error` (e.g. ENOSPC). The environment
// variable ANTHESIS_INJECT_WRITE_FAILURE=ENOSPC[:after_bytes] (or EDQUOT, EIO, EFBIG)
// sets it when the first file is written; set_injected_write_failure overrides it
// (nullopt: writes work again).
struct InjectedWriteFailure {
    int error = 0;
    std::size_t after_bytes = 0;
};
void set_injected_write_failure(std::optional<InjectedWriteFailure> failure);

}  // namespace anthesis::io
