// Crash recovery: while the document has unsaved edits, a copy of it is written in the
// background to $XDG_STATE_HOME/anthesis/recovery-<pid>.json (~/.local/state when unset),
// atomically, at most every kInterval. A clean exit, or a save that leaves nothing unsaved,
// removes it. The next start finds a recovery file whose process is gone (a crash, a kill)
// and offers to restore it.
#pragma once

#include "app/editor.hpp"

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace anthesis::app {

// $XDG_STATE_HOME/anthesis, or ~/.local/state/anthesis.
std::filesystem::path state_dir();

// The recovery file's text for a document, and back. Throws PresetError (from the readers)
// when the text is not a recovery file.
std::string recovery_text(const Document& doc);
Document document_from_recovery(const std::string& text, const std::string& source);

// A recovery file left by a process that is gone.
struct Recovered {
    std::filesystem::path file;
    Document doc;
    std::filesystem::file_time_type written;
};
// The newest such file in `dir` that reads back; files that do not read back are named in
// `problems` and left alone.
std::optional<Recovered> find_recovery(const std::filesystem::path& dir, std::string& problems);

class RecoveryWriter {
  public:
    static constexpr std::chrono::milliseconds kInterval{1000};

    explicit RecoveryWriter(std::filesystem::path file);
    ~RecoveryWriter();  // stops; the file stays unless discard() was called
    RecoveryWriter(const RecoveryWriter&) = delete;
    RecoveryWriter& operator=(const RecoveryWriter&) = delete;

    // The document as it is now, to be written (the newest given wins).
    void keep(const Document& doc);
    // Nothing is unsaved: the file goes.
    void discard();
    // Blocks until what was given has been written or removed (tests, and quitting).
    void flush();
    const std::filesystem::path& file() const { return file_; }
    // The last write's failure, if any (a full disk): said once in the panel.
    std::string error() const;

  private:
    void run();

    std::filesystem::path file_;
    mutable std::mutex mutex_;
    std::condition_variable wake_, done_;
    std::optional<std::string> pending_;  // text to write
    bool remove_ = false, stop_ = false, busy_ = false;
    std::string error_;
    std::thread thread_;
};

}  // namespace anthesis::app
