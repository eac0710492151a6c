#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <utility>

namespace anthesis::io {

namespace {

std::string reason() {
    return std::strerror(errno);
}

// The injected write failure (a testing aid, see atomic_file.hpp).
struct Injection {
    std::mutex mutex;
    bool read_environment = false;
    std::optional<InjectedWriteFailure> failure;
    std::size_t budget = 0;  // bytes still written before write(2) fails
    std::string bad_setting;
};

Injection& injection() {
    static Injection state;
    return state;
}

// ANTHESIS_INJECT_WRITE_FAILURE=ENOSPC[:after_bytes]: read once, by the first write, so a
// test can make every file of a run fail exactly as a full disk would (no root needed,
// nothing mounted). Not meant for use outside tests.
void read_environment(Injection& state) {
    if (state.read_environment) {
        return;
    }
    state.read_environment = true;
    const char* value = std::getenv("ANTHESIS_INJECT_WRITE_FAILURE");
    if (value == nullptr || *value == '\0') {
        return;
    }
    const std::string text = value;
    const std::string name = text.substr(0, text.find(':'));
    static const std::pair<const char*, int> kErrors[] = {
        {"ENOSPC", ENOSPC}, {"EDQUOT", EDQUOT}, {"EIO", EIO}, {"EFBIG", EFBIG}};
    InjectedWriteFailure failure;
    for (const auto& [n, e] : kErrors) {
        if (name == n) {
            failure.error = e;
        }
    }
    bool ok = failure.error != 0;
    if (ok && name.size() < text.size()) {
        const std::string bytes = text.substr(name.size() + 1);
        char* end = nullptr;
        errno = 0;
        const unsigned long long n = std::strtoull(bytes.c_str(), &end, 10);
        ok = !bytes.empty() && bytes[0] != '-' && *end == '\0' && errno == 0;
        failure.after_bytes = static_cast<std::size_t>(n);
    }
    if (!ok) {
        state.bad_setting = "ANTHESIS_INJECT_WRITE_FAILURE='" + text +
                            "': expected ENOSPC, EDQUOT, EIO or EFBIG, then optionally "
                            ":BYTES (a testing aid)";
        return;
    }
    state.failure = failure;
    state.budget = failure.after_bytes;
}

// write(2), or, with a failure injected, write(2) on a disk that fills up: what fits in the
// budget is written, then the call fails with the injected errno.
ssize_t write_some(int fd, const char* data, std::size_t size) {
    Injection& state = injection();
    std::size_t allowed = size;
    {
        std::lock_guard<std::mutex> lock(state.mutex);
        read_environment(state);
        if (state.failure) {
            if (state.budget == 0) {
                errno = state.failure->error;
                return -1;
            }
            allowed = std::min(size, state.budget);
        }
    }
    const ssize_t n = ::write(fd, data, allowed);
    if (n > 0) {
        std::lock_guard<std::mutex> lock(state.mutex);
        if (state.failure) {
            state.budget -= std::min(state.budget, static_cast<std::size_t>(n));
        }
    }
    return n;
}

std::string bad_injection_setting() {
    Injection& state = injection();
    std::lock_guard<std::mutex> lock(state.mutex);
    read_environment(state);
    return state.bad_setting;
}

}  // namespace

void set_injected_write_failure(std::optional<InjectedWriteFailure> failure) {
    Injection& state = injection();
    std::lock_guard<std::mutex> lock(state.mutex);
    state.read_environment = true;  // the call wins over the environment
    state.bad_setting.clear();
    state.failure = failure;
    state.budget = failure ? failure->after_bytes : 0;
}

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), temp_(path_ + ".tmp-" + std::to_string(::getpid())) {
    if (const std::string bad = bad_injection_setting(); !bad.empty()) {
        throw IoError(path_ + ": cannot write: " + bad);
    }
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) {
        throw IoError(path_ + ": cannot write: " + reason());
    }
}

AtomicFile::~AtomicFile() {
    if (fd_ >= 0) {  // not committed: leave nothing behind
        ::close(fd_);
        ::unlink(temp_.c_str());
    }
}

void AtomicFile::fail(int error) {
    if (fd_ >= 0) {
        ::close(fd_);
        fd_ = -1;
    }
    ::unlink(temp_.c_str());
    throw IoError(path_ + ": cannot write: " + std::strerror(error));
}

void AtomicFile::write(std::string_view bytes) {
    if (fd_ < 0) {
        throw IoError(path_ + ": cannot write: the file is already closed");
    }
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = write_some(fd_, bytes.data() + done, bytes.size() - done);
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            fail(errno);
        }
        done += static_cast<std::size_t>(n);
    }
}

void AtomicFile::commit() {
    if (fd_ < 0) {
        throw IoError(path_ + ": cannot write: the file is already closed");
    }
    // A full disk may only show here (delayed allocation, network file systems).
    if (::fsync(fd_) != 0) {
        fail(errno);
    }
    const int fd = std::exchange(fd_, -1);
    if (::close(fd) != 0) {
        const int error = errno;
        ::unlink(temp_.c_str());
        throw IoError(path_ + ": cannot write: " + std::strerror(error));
    }
    if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
        const int error = errno;
        ::unlink(temp_.c_str());
        throw IoError(path_ + ": cannot write: " + std::strerror(error));
    }
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
    AtomicFile file(path);
    file.write(bytes);
    file.commit();
}

std::string read_file(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        throw IoError(path + ": cannot read: it is a folder, not a file");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw IoError(path + ": cannot read: " + reason());
    }
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) {
        throw IoError(path + ": cannot read: " + reason());
    }
    return buffer.str();
}

}  // namespace anthesis::io
