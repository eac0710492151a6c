#include "app/editor.hpp"

#include "io/preset.hpp"
#include "io/scene.hpp"

#include "anthesis/parameters.hpp"

#include <algorithm>
#include <utility>

namespace anthesis::app {

Document preset_document(const Parameters& params, const std::string& path) {
    Document d;
    d.kind = Document::Kind::Preset;
    d.path = path;
    d.scene.frames = params.animation.frames;
    d.scene.interval = params.animation.interval;
    d.scene.history = params.animation.history;
    SceneFlower f;
    f.params = params;
    f.preset = path.empty() ? "default" : path;
    d.scene.flowers.push_back(std::move(f));
    return d;
}

namespace {

// The document as its file would hold it (a preset: the flower's parameters).
nlohmann::json as_json(const Document& d) {
    if (d.kind == Document::Kind::Preset && d.scene.flowers.size() == 1) {
        return io::parameters_to_json(d.flower());
    }
    return io::scene_to_json(d.scene);
}

std::string shown(const nlohmann::json& v) {
    std::string s = v.dump();
    return s.size() > 24 ? s.substr(0, 21) + "..." : s;
}

// "/petals/growth/length/rate" → "petals.growth.length.rate"
std::string dotted(const std::string& pointer) {
    std::string out = pointer.empty() ? pointer : pointer.substr(1);
    std::replace(out.begin(), out.end(), '/', '.');
    return out;
}

// The first changed setting's key and a label for the change.
std::pair<std::string, std::string> change_of(const Document& before, const Document& after) {
    const nlohmann::json a = as_json(before), b = as_json(after);
    const nlohmann::json patch = nlohmann::json::diff(a, b);
    if (patch.empty()) {
        return {"", ""};
    }
    const nlohmann::json& first = patch.front();
    const std::string pointer = first.value("path", "");
    const std::string key = dotted(pointer);
    std::string label = key;
    const nlohmann::json::json_pointer at(pointer);
    const std::string op = first.value("op", "");
    if (op == "replace" && a.contains(at) && b.contains(at)) {
        label += ": " + shown(a.at(at)) + " \u2192 " + shown(b.at(at));
    } else if (op == "add") {
        label = "add " + key;
    } else if (op == "remove") {
        label = "remove " + key;
    }
    if (patch.size() > 1) {
        label += " (and " + std::to_string(patch.size() - 1) + " more)";
    }
    return {key, label};
}

// Whether going from a to b computes the scene from its start (a flower's bud, counts or
// delay, the flower count, the interval): the frames and settings from before are then
// gone from the simulation, so the step keeps a copy of it to undo to.
bool restarts(const SceneParams& a, const SceneParams& b) {
    if (a.flowers.size() != b.flowers.size() || a.interval != b.interval) {
        return true;
    }
    for (std::size_t i = 0; i < a.flowers.size(); ++i) {
        if (structure_differs(a.flowers[i].params, b.flowers[i].params) ||
            a.flowers[i].delay != b.flowers[i].delay) {
            return true;
        }
    }
    return false;
}

}  // namespace

std::string describe_change(const Document& before, const Document& after) {
    return change_of(before, after).second;
}

Editor::Editor(Document doc) : doc_(std::move(doc)), worker_(doc_.scene) {}

void Editor::push(Step s) {
    for (const Step& r : redo_) {
        forget(r);
    }
    redo_.clear();
    undo_.push_back(std::move(s));
    if (undo_.size() > kMostSteps) {
        forget(undo_.front());
        undo_.erase(undo_.begin());
    }
}

void Editor::forget(const Step& s) {
    if (s.before_checkpoint != 0) {
        worker_.forget(s.before_checkpoint);
    }
    if (s.after_checkpoint != 0) {
        worker_.forget(s.after_checkpoint);
    }
}

bool Editor::commit(const Document& next, int frame, bool merge) {
    const auto [key, label] = change_of(doc_, next);
    if (key.empty()) {
        return false;
    }
    const bool merged = merge && !undo_.empty() && undo_.back().kind == StepKind::Edit &&
                        undo_.back().key == key && redo_.empty();
    const std::uint64_t before = version_;
    version_ = next_version_++;
    if (merged) {
        Step& s = undo_.back();
        s.after = next;
        s.after_version = version_;
        s.label = change_of(s.before, next).second;
        s.frame = std::min(s.frame, frame);
    } else {
        Step s;
        s.kind = StepKind::Edit;
        s.label = label;
        s.key = key;
        s.before = doc_;
        s.after = next;
        s.frame = frame;
        s.before_version = before;
        s.after_version = version_;
        if (restarts(doc_.scene, next.scene)) {
            s.before_checkpoint = next_checkpoint_++;
            worker_.checkpoint(s.before_checkpoint);
        }
        push(std::move(s));
    }
    doc_ = next;
    worker_.update(doc_.scene, frame);
    return true;
}

void Editor::load(Document next, const std::string& label, bool saved) {
    Step s;
    s.kind = StepKind::Load;
    s.label = label;
    s.before = doc_;
    s.after = next;
    s.before_version = version_;
    s.before_checkpoint = next_checkpoint_++;  // undone, the simulation comes back as it was
    worker_.checkpoint(s.before_checkpoint);
    // A document read from its file is saved as it is.
    version_ = next_version_++;
    s.after_version = version_;
    if (saved) {
        saved_version_ = version_;
    }
    push(std::move(s));
    doc_ = std::move(next);
    worker_.reset(doc_.scene);
}

void Editor::begin_drag(int frame) {
    if (drag_open_) {
        return;
    }
    drag_ = Step{};
    drag_.kind = StepKind::Drag;
    drag_.label = "drag a control point";
    drag_.frame = frame;
    drag_.before = drag_.after = doc_;
    drag_.before_version = drag_.after_version = version_;
    drag_.before_checkpoint = next_checkpoint_++;
    worker_.checkpoint(drag_.before_checkpoint);
    drag_open_ = true;
}

void Editor::end_drag() {
    if (!drag_open_) {
        return;
    }
    drag_open_ = false;
    drag_.after_checkpoint = next_checkpoint_++;
    worker_.checkpoint(drag_.after_checkpoint);
    push(std::move(drag_));
}

std::vector<std::string> Editor::undo_labels() const {
    std::vector<std::string> out;
    for (auto it = undo_.rbegin(); it != undo_.rend(); ++it) {
        out.push_back(it->label);
    }
    return out;
}

std::vector<std::string> Editor::redo_labels() const {
    std::vector<std::string> out;
    for (auto it = redo_.rbegin(); it != redo_.rend(); ++it) {
        out.push_back(it->label);
    }
    return out;
}

void Editor::apply(const Document& doc, StepKind kind, int frame, std::uint64_t checkpoint) {
    doc_ = doc;
    if (checkpoint != 0) {  // the simulation as it was: its frames and settings exactly
        worker_.restore(checkpoint);
    } else if (kind == StepKind::Load) {
        worker_.reset(doc_.scene);
    } else {
        worker_.update(doc_.scene, frame);
    }
}

int Editor::undo() {
    return travel(undo_, redo_, false);
}

int Editor::redo() {
    return travel(redo_, undo_, true);
}

// Takes the newest step off `from`, puts the document (and the simulation) as it was
// before it (`forward`: after it), and keeps the step on `to`.
int Editor::travel(std::vector<Step>& from, std::vector<Step>& to, bool forward) {
    if (drag_open_ || from.empty()) {
        return -1;
    }
    Step s = std::move(from.back());
    from.pop_back();
    apply(forward ? s.after : s.before, s.kind, s.frame,
          forward ? s.after_checkpoint : s.before_checkpoint);
    version_ = forward ? s.after_version : s.before_version;
    const int frame = s.kind == StepKind::Load ? 0 : s.frame;
    to.push_back(std::move(s));
    return frame;
}

void Editor::saved(const std::string& path) {
    doc_.path = path;
    saved_version_ = version_;
}

}  // namespace anthesis::app
