#include "app/sim_worker.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <utility>

namespace anthesis::app {

SimWorker::SimWorker(SceneParams scene)
    : sim_(std::make_unique<SceneSimulation>(std::move(scene))) {
    setting_ = make_setting();
    status_.frame_count = sim_->frame_count();
    thread_ = std::thread([this] { run(); });
}

SimWorker::~SimWorker() {
    {
        const std::lock_guard lock(mutex_);
        stop_ = true;
        commands_.clear();
    }
    wake_.notify_all();
    thread_.join();
}

void SimWorker::give(Command c) {
    {
        const std::lock_guard lock(mutex_);
        commands_.push_back(std::move(c));
        ++given_;
        status_.pending = true;
    }
    wake_.notify_all();
}

void SimWorker::reset(SceneParams scene) {
    give(Reset{std::move(scene)});
}
void SimWorker::update(SceneParams scene, int from_frame) {
    give(Update{std::move(scene), from_frame});
}
void SimWorker::set_push(std::optional<ScenePush> push) {
    give(SetPush{std::move(push)});
}
void SimWorker::relax(int k) {
    give(Relax{k});
}
void SimWorker::checkpoint(std::uint64_t id) {
    give(Checkpoint{id});
}
void SimWorker::restore(std::uint64_t id) {
    give(Restore{id});
}
void SimWorker::forget(std::uint64_t id) {
    give(Forget{id});
}

void SimWorker::show(int k) {
    {
        const std::lock_guard lock(mutex_);
        if (k == shown_) {
            return;
        }
        shown_ = k;
    }
    wake_.notify_all();
}

FrameSnapshot SimWorker::frame(int k) const {
    const std::lock_guard lock(mutex_);
    FrameSnapshot s;
    if (published_.empty()) {
        return s;
    }
    auto it = published_.upper_bound(k);
    if (it != published_.begin()) {
        --it;  // the newest at or before k
    }
    s.frame = it->second.frame;
    s.setting = it->second.setting;
    s.revision = status_.revision;
    return s;
}

bool SimWorker::ready(int k) const {
    const std::lock_guard lock(mutex_);
    k = std::clamp(k, 0, std::max(0, status_.frame_count - 1));
    return applied_ == given_ && published_.count(k) != 0;
}

WorkerStatus SimWorker::status() const {
    const std::lock_guard lock(mutex_);
    return status_;
}

std::shared_ptr<const RunSetting> SimWorker::setting() const {
    const std::lock_guard lock(mutex_);
    return setting_;
}

void SimWorker::wait_for(int k) const {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] {
        const int last = std::max(0, status_.frame_count - 1);
        const int want = std::clamp(k, 0, last);
        return applied_ == given_ &&
               (published_.count(want) != 0 || (!status_.error.empty() && status_.computing < 0));
    });
}

void SimWorker::wait_idle() const {
    std::unique_lock lock(mutex_);
    done_.wait(lock,
               [&] { return applied_ == given_ && status_.computing < 0 && next_frame() < 0; });
}

std::shared_ptr<const RunSetting> SimWorker::make_setting() const {
    auto s = std::make_shared<RunSetting>();
    s->scene = sim_->parameters();
    for (std::size_t i = 0; i < s->scene.flowers.size(); ++i) {
        s->runs.push_back(sim_->flower_parameters(i));
        s->growth.push_back(sim_->growth(i));
    }
    s->push = sim_->push();
    return s;
}

int SimWorker::apply(Command& command) {
    const int none = sim_->frame_count();
    return std::visit(
        [&](auto& c) -> int {
            using T = std::decay_t<decltype(c)>;
            if constexpr (std::is_same_v<T, Reset>) {
                sim_ = std::make_unique<SceneSimulation>(std::move(c.scene));
                return 0;
            } else if constexpr (std::is_same_v<T, Update>) {
                return sim_->update(std::move(c.scene), c.from);
            } else if constexpr (std::is_same_v<T, SetPush>) {
                sim_->set_push(c.push);
                return none;  // frames computed from now on feel it
            } else if constexpr (std::is_same_v<T, Relax>) {
                const int k = std::clamp(c.frame, 0, std::max(0, sim_->frame_count() - 1));
                sim_->relax(k);
                return k;
            } else if constexpr (std::is_same_v<T, Checkpoint>) {
                checkpoints_[c.id] = std::make_unique<SceneSimulation>(*sim_);
                return none;
            } else if constexpr (std::is_same_v<T, Restore>) {
                const auto it = checkpoints_.find(c.id);
                if (it == checkpoints_.end()) {
                    return none;
                }
                sim_ = std::make_unique<SceneSimulation>(*it->second);
                return 0;
            } else {
                checkpoints_.erase(c.id);
                return none;
            }
        },
        command);
}

int SimWorker::next_frame() const {
    if (!status_.error.empty() || status_.frame_count <= 0) {
        return -1;
    }
    const int last = status_.frame_count - 1;
    const int shown = std::clamp(shown_, 0, last);
    // Every frame kept: all of them, the one shown first if it is ahead of the rest (the
    // frames before it come on the way). A bounded history: the one shown only.
    const int target = status_.kept_all ? last : shown;
    if (published_.count(target) != 0 && (!status_.kept_all || published_.count(shown) != 0)) {
        // With every frame kept, frames 0 .. computed − 1 are all published.
        return -1;
    }
    const int goal = status_.kept_all && published_.count(shown) == 0 ? shown : target;
    const auto after = published_.lower_bound(goal);
    return after == published_.begin() ? 0 : std::prev(after)->first + 1;
}

void SimWorker::republish(int first_changed, std::shared_ptr<const RunSetting> setting) {
    published_.erase(published_.lower_bound(first_changed), published_.end());
    for (auto it = published_.begin(); it != published_.end();) {
        it = sim_->is_kept(it->first) ? std::next(it) : published_.erase(it);
    }
    setting_ = std::move(setting);
    status_.frame_count = sim_->frame_count();
    status_.computed = sim_->computed_frames();
    status_.kept = sim_->kept_frames();
    status_.kept_all = sim_->parameters().history == 0;
    status_.history_bytes = sim_->history_bytes();
    status_.error = sim_->error();
    ++status_.revision;
}

void SimWorker::run() {
    // Below the window's threads (and the GL driver's, which llvmpipe runs on every core):
    // where they compete for a core, the window's frame comes first and the simulation
    // takes what is left. The scene's own threads, started from here, inherit it.
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kNice);
    std::unique_lock lock(mutex_);
    for (;;) {
        wake_.wait(lock, [&] { return stop_ || !commands_.empty() || next_frame() >= 0; });
        if (stop_) {
            return;
        }
        if (!commands_.empty()) {
            std::deque<Command> batch;
            batch.swap(commands_);
            const std::uint64_t count = batch.size();
            lock.unlock();
            int first = sim_->frame_count();
            for (Command& c : batch) {
                first = std::min(first, apply(c));
            }
            // A relaxed frame is published again at once: it is the one the window shows.
            std::optional<int> relaxed;
            for (const Command& c : batch) {
                if (const auto* r = std::get_if<Relax>(&c)) {
                    relaxed = std::clamp(r->frame, 0, std::max(0, sim_->frame_count() - 1));
                }
            }
            std::shared_ptr<const SceneFrame> again;
            if (relaxed && sim_->is_kept(*relaxed)) {
                again = std::make_shared<const SceneFrame>(sim_->frame(*relaxed));
            }
            std::shared_ptr<const RunSetting> made = make_setting();
            lock.lock();
            republish(first, std::move(made));
            if (again) {
                const int k = again->frame;
                published_[k] = Published{std::move(again), setting_};
            }
            applied_ += count;
            status_.pending = !commands_.empty();
            done_.notify_all();
            continue;
        }
        const int k = next_frame();
        status_.computing = k;
        status_.target = status_.kept_all ? status_.frame_count - 1 : shown_;
        lock.unlock();
        const SceneFrame& f = sim_->frame(k);
        auto copy = f.frame == k ? std::make_shared<const SceneFrame>(f) : nullptr;
        const std::vector<double> seconds = sim_->flower_seconds();
        lock.lock();
        status_.computing = -1;
        if (copy) {
            published_[k] = Published{std::move(copy), setting_};
        }
        // Frames the history dropped to make room are no longer published.
        for (auto it = published_.begin(); it != published_.end();) {
            it = sim_->is_kept(it->first) ? std::next(it) : published_.erase(it);
        }
        status_.computed = sim_->computed_frames();
        status_.kept = sim_->kept_frames();
        status_.history_bytes = sim_->history_bytes();
        status_.error = sim_->error();
        status_.flower_seconds = seconds;
        done_.notify_all();
    }
}

}  // namespace anthesis::app
