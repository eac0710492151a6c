// The app's "Render" button: POV-Ray run as a separate process on the exported scene of
// the current frame, watched without blocking the window, cancellable; the image is
// written under a temporary name and renamed only when POV-Ray succeeds.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace anthesis::app {

// Whether an executable of that name is on PATH.
inline bool on_path(const std::string& name) {
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
        if (!dir.empty() && ::access((dir + "/" + name).c_str(), X_OK) == 0) {
            return true;
        }
    }
    return false;
}

class PovrayRender {
  public:
    ~PovrayRender() { cancel(); }

    // Starts `povray` on `scene`, writing `image`; returns an error message or "".
    std::string start(const std::string& scene, const std::string& image, int width, int height) {
        if (!on_path("povray")) {  // nothing is started and no image written
            return "povray is not installed (no povray on PATH; apt-get install povray): "
                   "nothing was rendered; the scene was written to " +
                   scene;
        }
        image_ = image;
        temp_ = image + ".partial.png";
        log_ = scene + ".log";
        std::vector<std::string> args = {"povray",
                                         "+I" + scene,
                                         "+O" + temp_,
                                         "+W" + std::to_string(width),
                                         "+H" + std::to_string(height),
                                         "+A",
                                         "-D",
                                         "+GA" + log_,
                                         "-GS",
                                         "-GR"};
        std::vector<char*> argv;
        for (std::string& a : args) {
            argv.push_back(a.data());
        }
        argv.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
        posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
        const int rc = posix_spawnp(&pid_, "povray", &actions, nullptr, argv.data(), environ);
        posix_spawn_file_actions_destroy(&actions);
        if (rc != 0) {
            pid_ = -1;
            return std::string("cannot start povray: ") + std::strerror(rc) +
                   "; the scene was written to " + scene;
        }
        return "";
    }

    bool running() const { return pid_ > 0; }

    // Polls the process; when it has ended returns true with `error` empty on success.
    bool finished(std::string& error) {
        if (pid_ <= 0) {
            return false;
        }
        int status = 0;
        if (::waitpid(pid_, &status, WNOHANG) != pid_) {
            return false;
        }
        pid_ = -1;
        if (WIFEXITED(status) && WEXITSTATUS(status) == 0 &&
            std::rename(temp_.c_str(), image_.c_str()) == 0) {
            error.clear();
        } else {
            std::remove(temp_.c_str());
            error = "POV-Ray failed (see " + log_ + ")";
        }
        return true;
    }

    void cancel() {
        if (pid_ > 0) {
            ::kill(pid_, SIGTERM);
            int status = 0;
            ::waitpid(pid_, &status, 0);
            pid_ = -1;
            std::remove(temp_.c_str());
        }
    }

    const std::string& image() const { return image_; }

  private:
    pid_t pid_ = -1;
    std::string image_, temp_, log_;
};

}  // namespace anthesis::app
