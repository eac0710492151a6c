#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace anthesis::io {

namespace {

std::string reason() {
    return std::strerror(errno);
}

}  // namespace

void write_file_atomically(const std::string& path, std::string_view bytes) {
    const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        throw IoError(path + ": cannot write: " + reason());
    }
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            const std::string why = reason();
            ::close(fd);
            ::unlink(tmp.c_str());
            throw IoError(path + ": cannot write: " + why);
        }
        done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0 || ::close(fd) != 0) {
        const std::string why = reason();
        ::unlink(tmp.c_str());
        throw IoError(path + ": cannot write: " + why);
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string why = reason();
        ::unlink(tmp.c_str());
        throw IoError(path + ": cannot write: " + why);
    }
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
