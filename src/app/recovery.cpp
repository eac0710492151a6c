#include "app/recovery.hpp"

#include "io/atomic_file.hpp"
#include "io/preset.hpp"
#include "io/scene.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <system_error>
#include <utility>

namespace anthesis::app {

std::filesystem::path state_dir() {
    if (const char* xdg = std::getenv("XDG_STATE_HOME"); xdg != nullptr && xdg[0] == '/') {
        return std::filesystem::path(xdg) / "anthesis";
    }
    const char* home = std::getenv("HOME");
    return std::filesystem::path(home != nullptr && home[0] != '\0' ? home : "/tmp") / ".local" /
           "state" / "anthesis";
}

std::string recovery_text(const Document& doc) {
    const bool preset = doc.kind == Document::Kind::Preset && doc.scene.flowers.size() == 1;
    const nlohmann::json out = {
        {"anthesis_recovery", 1},
        {"kind", preset ? "preset" : "scene"},
        {"path", doc.path},
        {"document", preset ? io::parameters_to_json(doc.flower()) : io::scene_to_json(doc.scene)}};
    return out.dump(1) + "\n";
}

Document document_from_recovery(const std::string& text, const std::string& source) {
    const nlohmann::json j = io::parse_json(text, source);
    if (!j.is_object() || !j.contains("anthesis_recovery") || !j.contains("document") ||
        !j.contains("kind") || !j["kind"].is_string()) {
        throw io::PresetError(source + ": not an Anthesis recovery file");
    }
    const std::string path = j.value("path", std::string());
    if (j["kind"] == "preset") {
        return preset_document(io::parameters_from_json(j["document"], source + ": document"),
                               path);
    }
    Document d;
    d.kind = Document::Kind::Scene;
    d.path = path;
    const std::string folder =
        path.empty() ? std::string(".") : std::filesystem::path(path).parent_path().string();
    d.scene =
        io::scene_from_json(j["document"], source + ": document", folder.empty() ? "." : folder);
    return d;
}

namespace {

// The process id a recovery file's name carries ("recovery-1234.json"), or 0.
long pid_of(const std::filesystem::path& file) {
    const std::string name = file.filename().string();
    const std::string head = "recovery-", tail = ".json";
    if (name.size() <= head.size() + tail.size() || name.compare(0, head.size(), head) != 0 ||
        name.compare(name.size() - tail.size(), tail.size(), tail) != 0) {
        return 0;
    }
    char* end = nullptr;
    const std::string digits = name.substr(head.size(), name.size() - head.size() - tail.size());
    const long pid = std::strtol(digits.c_str(), &end, 10);
    return end != nullptr && *end == '\0' && pid > 0 ? pid : 0;
}

bool alive(long pid) {
    return pid == static_cast<long>(getpid()) || kill(static_cast<pid_t>(pid), 0) == 0 ||
           errno == EPERM;
}

}  // namespace

std::optional<Recovered> find_recovery(const std::filesystem::path& dir, std::string& problems) {
    std::optional<Recovered> best;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
        const long pid = pid_of(entry.path());
        if (pid == 0 || alive(pid)) {
            continue;
        }
        try {
            Recovered r;
            r.file = entry.path();
            r.doc = document_from_recovery(io::read_file(r.file.string()), r.file.string());
            r.written = std::filesystem::last_write_time(r.file, ec);
            if (!best || r.written > best->written) {
                best = std::move(r);
            }
        } catch (const std::exception& e) {
            problems += std::string(problems.empty() ? "" : "; ") + e.what();
        }
    }
    return best;
}

RecoveryWriter::RecoveryWriter(std::filesystem::path file) : file_(std::move(file)) {
    thread_ = std::thread([this] { run(); });
}

RecoveryWriter::~RecoveryWriter() {
    {
        const std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

void RecoveryWriter::keep(const Document& doc) {
    std::string text = recovery_text(doc);
    {
        const std::lock_guard lock(mutex_);
        pending_ = std::move(text);
        remove_ = false;
    }
    wake_.notify_all();
}

void RecoveryWriter::discard() {
    {
        const std::lock_guard lock(mutex_);
        pending_.reset();
        remove_ = true;
    }
    wake_.notify_all();
}

void RecoveryWriter::flush() {
    std::unique_lock lock(mutex_);
    wake_.notify_all();
    done_.wait(lock, [&] { return !pending_ && !remove_ && !busy_; });
}

std::string RecoveryWriter::error() const {
    const std::lock_guard lock(mutex_);
    return error_;
}

void RecoveryWriter::run() {
    std::unique_lock lock(mutex_);
    auto last = std::chrono::steady_clock::now() - kInterval;
    for (;;) {
        wake_.wait(lock, [&] { return stop_ || pending_ || remove_; });
        if (remove_) {
            remove_ = false;
            busy_ = true;
            lock.unlock();
            std::error_code ec;
            std::filesystem::remove(file_, ec);
            lock.lock();
            busy_ = false;
            done_.notify_all();
            continue;
        }
        if (!pending_) {
            return;  // stopping, nothing left to write
        }
        // At most one write per interval: a burst of edits writes its latest once.
        const auto due = last + kInterval;
        if (!stop_ && std::chrono::steady_clock::now() < due &&
            wake_.wait_until(lock, due, [&] { return stop_ || remove_; })) {
            continue;  // removed (or stopping) meanwhile: handled above
        }
        if (!pending_) {
            continue;
        }
        std::string text = std::move(*pending_);
        pending_.reset();
        busy_ = true;
        lock.unlock();
        std::string failure;
        try {
            std::filesystem::create_directories(file_.parent_path());
            io::write_file_atomically(file_.string(), text);
        } catch (const std::exception& e) {
            failure = e.what();
        }
        last = std::chrono::steady_clock::now();
        lock.lock();
        busy_ = false;
        error_ = failure;
        done_.notify_all();
        if (stop_ && !pending_) {
            return;
        }
    }
}

}  // namespace anthesis::app
