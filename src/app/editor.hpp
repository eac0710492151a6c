// What the app edits, with its undo history, handed to the simulation worker: the part of
// the app that knows nothing of the window, so the tests drive it as the panel does.
//
// The document is a scene; a preset is the scene of its one flower (Document::Kind only
// says which kind of file it is saved as). Every edit is a step of the history, named by
// what it changed ("petals.count: 5 → 8"); the ticks of one slider drag are one step. An
// undone step puts the document back as it was, effective from the frame the edit was
// made at (frames before it were never changed). A drag of a control point changes no
// parameter but the states themselves: its step keeps a copy of the simulation from
// before and after it, so undoing it gives back the very frames there were.
#pragma once

#include "app/sim_worker.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace anthesis::app {

struct Document {
    enum class Kind { Preset, Scene };
    Kind kind = Kind::Preset;
    SceneParams scene;  // a preset: the scene of its one flower
    std::string path;   // the file it came from or was saved to; empty: none yet
    // The preset's flower (a preset has exactly one).
    const Parameters& flower() const { return scene.flowers.front().params; }
};

// A preset as a document: a scene of its one flower, with the preset's timeline.
Document preset_document(const Parameters& params, const std::string& path);
// What a change from `before` to `after` edits, for the Edit menu: the first setting that
// differs, as its file names it, with its old and new value ("petals.count: 5 → 8"), and
// how many more there are.
std::string describe_change(const Document& before, const Document& after);

class Editor {
  public:
    explicit Editor(Document doc);

    // The document as the simulation has it (the last commit, load, undo or redo).
    const Document& document() const { return doc_; }
    SimWorker& worker() { return worker_; }
    const SimWorker& worker() const { return worker_; }

    // An edited document, effective from frame `frame`: a step of the history (merged into
    // the step before when `merge` and it changed the same setting: one slider drag).
    // Returns false, recording nothing, when nothing changed.
    bool commit(const Document& next, int frame, bool merge = false);
    // A new document (a preset or a scene opened, "New"): computed from its start. `saved`:
    // it is as its file has it (else, as restored edits are, unsaved).
    void load(Document next, const std::string& label, bool saved = true);
    // A control point drag on frame `frame`: start before the first push, end after the
    // flower was let go (and settled).
    void begin_drag(int frame);
    void end_drag();
    bool dragging() const { return drag_open_; }

    bool can_undo() const { return !undo_.empty(); }
    bool can_redo() const { return !redo_.empty(); }
    // What Undo and Redo would do, newest first.
    std::vector<std::string> undo_labels() const;
    std::vector<std::string> redo_labels() const;
    // Undoes (redoes) the newest step; returns the frame it takes effect at, or −1 if there
    // was none.
    int undo();
    int redo();

    // Whether the document differs from the file it was last saved to or read from.
    bool dirty() const { return version_ != saved_version_; }
    // The document was written to `path` (it becomes the document's path).
    void saved(const std::string& path);
    // Counts every change of the document (edits, undo, redo, loads): the recovery file is
    // written again when it moves.
    std::uint64_t version() const { return version_; }

    // The most steps kept; older ones are forgotten.
    static constexpr std::size_t kMostSteps = 200;

  private:
    enum class StepKind { Edit, Load, Drag };
    struct Step {
        StepKind kind = StepKind::Edit;
        std::string label;
        Document before, after;
        int frame = 0;  // an edit: the frame it took effect at
        std::uint64_t before_version = 0, after_version = 0;
        std::uint64_t before_checkpoint = 0, after_checkpoint = 0;  // a drag's
        std::string key;  // an edit's first changed setting (what a merge must match)
    };
    void push(Step s);
    void forget(const Step& s);
    void apply(const Document& doc, StepKind kind, int frame, std::uint64_t checkpoint);
    int travel(std::vector<Step>& from, std::vector<Step>& to, bool forward);

    Document doc_;
    SimWorker worker_;
    std::vector<Step> undo_, redo_;
    std::uint64_t version_ = 0, saved_version_ = 0, next_version_ = 1;
    std::uint64_t next_checkpoint_ = 1;
    bool drag_open_ = false;
    Step drag_;
};

}  // namespace anthesis::app
