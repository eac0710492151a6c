// Where the app keeps what should outlive a run: the panel layout and the recent presets,
// under $XDG_CONFIG_HOME/anthesis (or ~/.config/anthesis).
#pragma once

#include "io/atomic_file.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace anthesis::app {

inline std::filesystem::path config_dir() {
    namespace fs = std::filesystem;
    fs::path base;
    if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg != nullptr && *xdg != '\0') {
        base = xdg;
    } else if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
        base = fs::path(home) / ".config";
    } else {
        base = fs::temp_directory_path();
    }
    std::error_code ec;
    fs::create_directories(base / "anthesis", ec);
    return base / "anthesis";
}

// The most recently used preset files, newest first, at most kMaxRecent.
class RecentFiles {
  public:
    static constexpr std::size_t kMaxRecent = 8;

    explicit RecentFiles(std::filesystem::path file) : file_(std::move(file)) {
        std::ifstream in(file_);
        std::string line;
        while (std::getline(in, line) && paths_.size() < kMaxRecent) {
            if (!line.empty()) {
                paths_.push_back(line);
            }
        }
    }

    // Puts `path` first and writes the list (atomically: a failed write leaves the old
    // list on disk as it was); returns "" or the error, naming the file and the reason.
    std::string add(const std::string& path) {
        const std::string absolute = std::filesystem::absolute(path).lexically_normal().string();
        std::vector<std::string> next{absolute};
        for (const std::string& p : paths_) {
            if (p != absolute && next.size() < kMaxRecent) {
                next.push_back(p);
            }
        }
        paths_ = std::move(next);
        std::string text;
        for (const std::string& p : paths_) {
            text += p + "\n";
        }
        try {
            io::write_file_atomically(file_.string(), text);
        } catch (const io::IoError& e) {
            return e.what();  // the list in memory is right; only the one on disk is old
        }
        return "";
    }

    const std::vector<std::string>& paths() const { return paths_; }

  private:
    std::filesystem::path file_;
    std::vector<std::string> paths_;
};

}  // namespace anthesis::app
