// The open and save dialogs, and the export progress window.
#include "app/panel/sections.hpp"

#include "app/actions.hpp"
#include "io/frame_pattern.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>

namespace anthesis::app {

namespace {

// A modal asking for a file path (Enter accepts, Escape cancels), optionally listing the
// recent presets to pick from.
void path_dialog(AppState& state, const char* title, const char* prompt, const char* accept,
                 bool show_recent, void (*action)(AppState&, const std::string&),
                 void (*options)(AppState&) = nullptr) {
    ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing,
                            ImVec2(0.5f, 0.5f));
    if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        return;
    }
    ImGui::TextUnformatted(prompt);
    ImGui::SetNextItemWidth(420.0f);
    if (ImGui::IsWindowAppearing()) {
        ImGui::SetKeyboardFocusHere();
    }
    bool enter =
        ImGui::InputText("##path", &state.path_input, ImGuiInputTextFlags_EnterReturnsTrue);
    if (options != nullptr) {  // more fields under the path; Enter in any of them accepts
        options(state);
        enter = enter || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter));
    }
    if (show_recent && !state.recent.paths().empty()) {
        ImGui::TextDisabled("Recent:");
        for (const std::string& p : state.recent.paths()) {
            if (ImGui::Selectable(p.c_str(), p == state.path_input)) {
                state.path_input = p;
            }
        }
    }
    if (ImGui::Button(accept) || enter) {
        action(state, state.path_input);
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}
// Whether the key of letter c (either case) was typed this frame.
bool typed(char c) {
    const ImVector<ImWchar>& queue = ImGui::GetIO().InputQueueCharacters;
    for (const ImWchar w : queue) {
        if (w == static_cast<ImWchar>(c) || w == static_cast<ImWchar>(c - 'a' + 'A')) {
            return true;
        }
    }
    return false;
}

// A modal in the middle of the window, open while `wanted`: opened when it is first
// wanted, closed once it no longer is. True while its body is to be drawn (then the caller
// ends it with ImGui::EndPopup).
bool centred_modal(const char* title, bool wanted) {
    if (wanted && !ImGui::IsPopupOpen(title)) {
        ImGui::OpenPopup(title);
    }
    ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing,
                            ImVec2(0.5f, 0.5f));
    if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        return false;
    }
    if (!wanted) {
        ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
        return false;
    }
    return true;
}

// "Save your edits?" before something that would lose them (quit, open another file):
// Save (then go on, if the save worked), Don't save, or Cancel (Escape).
void unsaved_dialog(AppState& state) {
    if (!centred_modal("Unsaved edits", state.discard.has_value())) {
        return;
    }
    ImGui::Text("%s has edits that are not saved.", state.document_name().c_str());
    ImGui::Text("Save them before you %s?", state.discard->what.c_str());
    const bool named = !state.doc.path.empty();
    if (ImGui::Button(named ? "Save (Enter)" : "Save as... (Enter)") ||
        ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter))) {
        if (named) {
            save_document(state);
            if (!state.editor.dirty()) {
                const auto proceed = std::move(state.discard->proceed);
                state.discard.reset();
                proceed();
            }
        } else {
            state.discard.reset();  // the save dialog asks for a name; the user goes on after
            save_document(state);
        }
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Don't save (D)") || typed('d')) {
        const auto proceed = std::move(state.discard->proceed);
        state.discard.reset();
        if (state.recovery) {
            state.recovery->discard();
        }
        proceed();
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
        state.discard.reset();
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}

// At start, unsaved edits a run that did not end cleanly left: Restore, or Discard them.
void recovery_dialog(AppState& state) {
    if (!centred_modal("Restore unsaved edits?", state.recovered.has_value())) {
        return;
    }
    const Document& d = state.recovered->doc;
    ImGui::Text("Anthesis did not close cleanly last time.");
    ImGui::Text("Unsaved edits of %s were kept:",
                d.path.empty() ? "an unnamed document" : d.path.c_str());
    ImGui::TextDisabled("%s", state.recovered->file.c_str());
    if (ImGui::Button("Restore") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter))) {
        restore_recovered(state);
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard")) {
        std::error_code ec;
        std::filesystem::remove(state.recovered->file, ec);
        state.recovered.reset();
        state.say("The unsaved edits of the last run were discarded");
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}

}  // namespace

// Queues a long export or generation over the whole animation.
void start_job(AppState& state, Job::Kind kind, const std::string& path) {
    auto job = std::make_unique<Job>();
    job->kind = kind;
    job->path = path;
    job->last = state.frame_count() - 1;
    job->width = state.export_width;
    job->height = state.export_height;
    state.job = std::move(job);
}

// Export glTF…: the whole growth as one .glb, every gltf_step-th frame a keyframe. The file
// is opened at once, so a path that cannot be written is refused before any frame.
void start_gltf_job(AppState& state, const std::string& path) {
    if (path.size() < 5 || path.substr(path.size() - 4) != ".glb") {
        state.say("Export glTF: '" + path + "': expected a binary glTF file name ending in .glb",
                  true);
        return;
    }
    if (state.gltf_step < 1) {
        state.say("Export glTF: keyframe every " + std::to_string(state.gltf_step) +
                      " frames: expected 1 or more",
                  true);
        return;
    }
    try {
        auto file = std::make_unique<io::AtomicFile>(path);
        start_job(state, Job::Kind::Gltf, path);
        state.job->gltf_step = state.gltf_step;
        state.job->gltf_file = std::move(file);
        state.job->gltf = std::make_unique<render::GltfRecorder>(
            state.options,
            render::petal_marks(state.is_scene() ? state.scene().flowers.front().params
                                                 : state.params),
            state.scene().obstacles);
        state.gltf_path = path;
    } catch (const io::IoError& e) {
        state.job.reset();
        state.say(std::string("Export glTF: ") + e.what(), true);
    }
}

namespace {

// Export glTF…'s field under the path: how many frames apart the keyframes are.
void gltf_options(AppState& state) {
    ImGui::SetNextItemWidth(120.0f);
    ImGui::InputInt("Keyframe every N frames", &state.gltf_step);
    state.gltf_step = std::clamp(state.gltf_step, 1, std::max(1, state.frame_count() - 1));
    ImGui::TextDisabled(
        "%d frames: %d keyframes at %.3g s; Blender, three.js and glTF viewers "
        "play it",
        state.frame_count(),
        (state.frame_count() - 1) / state.gltf_step + 1 +
            ((state.frame_count() - 1) % state.gltf_step != 0),
        state.scene().interval * state.gltf_step);
}

}  // namespace

void draw_dialogs(AppState& state) {
    if (state.open_dialog) {
        ImGui::OpenPopup("Open preset");
        state.path_input = state.doc.path;
        state.open_dialog = false;
    }
    if (state.save_dialog) {
        ImGui::OpenPopup("Save preset as");
        state.path_input = state.doc.path.empty() ? "my-flower.json" : state.doc.path;
        state.save_dialog = false;
    }
    if (state.open_scene_dialog) {
        ImGui::OpenPopup("Open scene");
        state.path_input = state.is_scene() ? state.doc.path : "";
        state.open_scene_dialog = false;
    }
    if (state.save_scene_dialog) {
        ImGui::OpenPopup("Save scene as");
        state.path_input =
            state.is_scene() && !state.doc.path.empty() ? state.doc.path : "my-scene.json";
        state.save_scene_dialog = false;
    }
    if (state.gltf_dialog) {
        ImGui::OpenPopup("Export glTF");
        state.path_input = state.gltf_path;
        state.gltf_dialog = false;
    }
    if (state.add_flower_dialog) {
        ImGui::OpenPopup("Add flower from preset");
        state.path_input.clear();
        state.add_flower_dialog = false;
    }
    const ImVec2 centre = ImGui::GetMainViewport()->GetCenter();
    // Opening another file asks first when there are unsaved edits.
    path_dialog(state, "Open preset", "Preset file (JSON):", "Open", true,
                [](AppState& s, const std::string& path) {
                    unless_unsaved(s, "open " + path, [&s, path] { open_preset(s, path); });
                });
    path_dialog(state, "Save preset as", "Save every parameter to (JSON):", "Save", false,
                save_preset_to);
    path_dialog(state, "Open scene", "Scene file (JSON):", "Open", false,
                [](AppState& s, const std::string& path) {
                    unless_unsaved(s, "open scene " + path, [&s, path] { open_scene(s, path); });
                });
    unsaved_dialog(state);
    path_dialog(state, "Export glTF", "The whole growth as one binary glTF file (.glb):", "Export",
                false, start_gltf_job, gltf_options);
    recovery_dialog(state);
    path_dialog(state, "Save scene as",
                state.is_scene() ? "Save the scene, every flower whole, to (JSON):"
                                 : "Save this flower as a one-flower scene to (JSON):",
                "Save", false, save_scene_to);
    path_dialog(state, "Add flower from preset", "Preset file (JSON; empty: the default):", "Add",
                true, add_flower_from);
    if (state.povray.running()) {
        ImGui::SetNextWindowPos(centre, ImGuiCond_Always, ImVec2(0.5f, 0.5f));
        ImGui::Begin("POV-Ray", nullptr,
                     ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
        ImGui::Text("Rendering %s ...", state.povray.image().c_str());
        ImGui::ProgressBar(-1.0f * static_cast<float>(ImGui::GetTime()), ImVec2(320.0f, 0.0f),
                           "POV-Ray is rendering");
        if (ImGui::Button("Cancel")) {
            state.povray.cancel();
            state.say("Render cancelled; no image was left");
        }
        ImGui::End();
    }
    if (state.show_render && state.render_texture != 0) {
        ImGui::SetNextWindowSize(ImVec2(static_cast<float>(state.render_width) + 20.0f,
                                        static_cast<float>(state.render_height) + 60.0f),
                                 ImGuiCond_Appearing);
        ImGui::Begin("POV-Ray render", &state.show_render);
        ImGui::TextUnformatted(state.render_path.c_str());
        const ImVec2 avail = ImGui::GetContentRegionAvail();
        const float scale = std::min(avail.x / static_cast<float>(state.render_width),
                                     avail.y / static_cast<float>(state.render_height));
        ImGui::Image(
            reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(state.render_texture)),
            ImVec2(state.render_width * scale, state.render_height * scale));
        ImGui::End();
    }
    if (state.job) {
        const Job& job = *state.job;
        ImGui::SetNextWindowPos(centre, ImGuiCond_Always, ImVec2(0.5f, 0.5f));
        ImGui::Begin("Working", nullptr,
                     ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
        const char* what = job.kind == Job::Kind::Gif           ? "Writing the GIF"
                           : job.kind == Job::Kind::PngSequence ? "Writing PNG frames"
                           : job.kind == Job::Kind::Gltf        ? "Recording the glTF"
                                                                : "Generating all frames";
        if (job.encoding) {
            const std::size_t done = job.encoding->done,
                              of = std::max<std::size_t>(job.encoding->of, 1);
            ImGui::Text("Writing %s: organ %zu of %zu", job.path.c_str(), done,
                        job.encoding->organs);
            ImGui::ProgressBar(static_cast<float>(done) / static_cast<float>(of),
                               ImVec2(320.0f, 0.0f));
        } else {
            ImGui::Text("%s: frame %d of %d", what, job.next, job.last + 1);
            ImGui::ProgressBar(static_cast<float>(job.next) / static_cast<float>(job.last + 1),
                               ImVec2(320.0f, 0.0f));
        }
        if (ImGui::Button("Cancel")) {
            state.job.reset();  // a GIF in progress removes its temporary file
            state.say("Cancelled; nothing half-written was left");
        }
        ImGui::End();
    }
}

}  // namespace anthesis::app
