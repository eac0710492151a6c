// anthesis: the interactive app. A GLFW window with the shared renderer and a Dear ImGui
// panel; the simulation runs on a worker thread (sim_worker.hpp) and the geometry comes
// from the same library calls anthesis-render makes. This file sets the window up and runs
// its loop; input.cpp, view_interaction.cpp, jobs.cpp, headless.cpp and panel/ do the rest.
#include "app/actions.hpp"
#include "app/app_state.hpp"
#include "app/headless.hpp"
#include "app/input.hpp"
#include "app/jobs.hpp"
#include "app/panel.hpp"
#include "app/view_interaction.hpp"
#include "app/view_target.hpp"
#include "io/command_line.hpp"
#include "io/exporters.hpp"
#include "io/frame_pattern.hpp"
#include "render/gl.hpp"
#include "render/image_target.hpp"
#include "render/view_setup.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
#include <link.h>
#endif

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

// How many pixels of a view `height` pixels high the longest petal of the flower spans (the
// diagonal of its control points' box, at the distance of the flower's centre): what a
// lowered view's petal steps go by (ViewLevel::petal_steps).
float longest_petal_pixels(const anthesis::Flower& flower, const anthesis::render::Camera& camera,
                           int height) {
    double longest = 0.0;
    for (const anthesis::PetalState& petal : flower.petals) {
        anthesis::Box3 box;
        for (const anthesis::Vec3& p : petal.patch.p) {
            box.extend(p);
        }
        longest = std::max(longest, box.diagonal().norm());
    }
    const anthesis::Box3 all = flower.bounds();
    if (longest <= 0.0 || all.isEmpty()) {
        return 0.0f;
    }
    const anthesis::Vec3 c = all.center();
    const float distance =
        glm::length(camera.eye() - glm::vec3(static_cast<float>(c.x()), static_cast<float>(c.y()),
                                             static_cast<float>(c.z())));
    const float per_cm =
        0.5f * static_cast<float>(height) /
        (std::tan(0.5f * glm::radians(camera.fov_deg)) * std::max(distance, 1e-3f));
    return static_cast<float>(longest) * per_cm;
}

std::string g_glfw_error;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void on_glfw_error(int, const char* description) {
    g_glfw_error = description;
}

// Writes the panel layout (imgui.ini) atomically. A failure is said once (ImGui asks again
// every few seconds) and kept in `error`; the old file stays as it was.
void save_layout(anthesis::app::AppState& state, const std::string& path, std::string& error) {
    ImGui::GetIO().WantSaveIniSettings = false;
    std::size_t size = 0;
    const char* text = ImGui::SaveIniSettingsToMemory(&size);
    try {
        anthesis::io::write_file_atomically(path, std::string_view(text, size));
        error.clear();
    } catch (const anthesis::io::IoError& e) {
        if (error != e.what()) {
            error = e.what();
            state.say(error + " (the panel layout was not saved)", true);
        }
    }
}

#if defined(__SANITIZE_ADDRESS__)
// Under AddressSanitizer only: keeps every shared library loaded so far (GLFW's libGL, Xi,
// Xrandr..., Mesa's swrast_dri driver) mapped until the process ends. glfwTerminate and
// Mesa dlclose them, and LeakSanitizer, which runs after, no longer scans their data, so
// what only they still point to reads as leaked and under an unknown module that the
// suppressions (tests/lsan.supp) cannot name. Pinned, their memory stays reachable.
void keep_libraries_loaded_for_leak_check() {
    dl_iterate_phdr(
        [](dl_phdr_info* info, std::size_t, void*) {
            if (info->dlpi_name != nullptr && info->dlpi_name[0] != '\0') {
                // RTLD_NOLOAD: only a library already there; RTLD_NODELETE: never unmapped.
                dlopen(info->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
            }
            return 0;
        },
        nullptr);
}
#else
void keep_libraries_loaded_for_leak_check() {}
#endif

// The window's title: the document, a mark for unsaved edits, and the stretch read-out.
std::string title_of(anthesis::app::AppState& state) {
    std::string title = std::string("Anthesis - ") + (state.editor.dirty() ? "*" : "") +
                        (state.is_scene() ? "scene " : "") + state.document_name();
    if (state.is_scene()) {
        title += " - " + anthesis::app::counted(state.scene().flowers.size(), "flower");
    }
    if (!state.sim_error().empty()) {
        return title + " - the simulation diverged";
    }
    if (!state.snapshot) {
        return title + " - computing";
    }
    // Strain is each flower's own (a scaled flower's springs scale with it).
    double strain = 0.0;
    bool physics = false;
    for (const anthesis::Flower& f : state.snapshot.frame->flowers) {
        strain = f.physics ? std::max(strain, f.max_strain()) : strain;
        physics = physics || f.physics;
    }
    if (!state.is_scene() && physics) {
        return title + " - " + anthesis::app::strain_text(state.edited(), state.params.physics);
    }
    if (physics) {
        char text[64];
        std::snprintf(text, sizeof text, " - largest spring strain %.1f %%", 100.0 * strain);
        title += text;
    }
    return title;
}

// The recovery file follows the document: written while there are unsaved edits, gone
// when there are none.
void keep_recovery(anthesis::app::AppState& state) {
    if (!state.recovery || state.recovery_version == state.editor.version()) {
        return;
    }
    state.recovery_version = state.editor.version();
    if (state.editor.dirty()) {
        state.recovery->keep(state.editor.document());
    } else {
        state.recovery->discard();
    }
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{"anthesis: grows a flower from bud to bloom, live"};
    anthesis::io::ModelOptions model;
    model.add_to(cli);
    std::string start_frame;
    cli.add_option("--frame", start_frame, "frame to start at: a number, or 'last' (default 0)");
    std::string scene_path;
    cli.add_option("--scene", scene_path,
                   "scene JSON file: several flowers and obstacles (--set then applies to the "
                   "scene file's keys)");
    // Hidden: the frame-rate benchmark (scripts/app-fps.sh). Draws N frames after a few to
    // warm up in a mode (headless.hpp), prints each stage's mean and worst ms, the frame
    // time's percentiles and the frames per second, and exits.
    int benchmark_frames = 0;
    cli.add_option("--benchmark-frames", benchmark_frames,
                   "draw this many frames, print the time of each stage and exit")
        ->check(CLI::Range(1, 1000000))
        ->group("");
    std::string benchmark_mode = "play";
    cli.add_option("--benchmark-mode", benchmark_mode,
                   "play (the animation at its pace), paused, step (a new frame every frame) "
                   "slider (a growth slider changed every few frames, the camera orbiting) or "
                   "orbit (the camera orbiting alone)")
        ->check(CLI::IsMember({"play", "paused", "step", "slider", "orbit"}))
        ->group("");
    bool full_view = false;
    cli.add_flag("--full-view", full_view,
                 "the view always drawn in full (Fast view while moving off): the benchmark's "
                 "baseline")
        ->group("");
    // Hidden: the determinism check (tests/determinism.sh). Computes the flower or scene the
    // app set up, as the window would show it, up to FRAME (a number or 'last'), prints its
    // state hash as anthesis-render --hash does and exits, without opening a window.
    std::string print_hash_frame;
    cli.add_option("--print-hash", print_hash_frame,
                   "compute up to FRAME, print its state hash and exit (no window)")
        ->group("");
    // Hidden: the recovery test (tests/app_recovery.sh). Restores the unsaved edits a run
    // that did not end cleanly left, without asking.
    bool restore = false;
    cli.add_flag("--restore", restore, "restore unsaved edits left by a crash without asking")
        ->group("");
    if (auto status = anthesis::io::parse_command_line(cli, argc, argv, "anthesis")) {
        return *status;
    }

    // With a scene, --set is the scene's; the preset (if any) is only the flower the app
    // falls back on when the scene cannot be read.
    anthesis::io::ModelOptions flower_model = model;
    if (!scene_path.empty()) {
        flower_model.overrides.clear();
    }
    const std::optional<anthesis::Parameters> loaded = flower_model.load("anthesis");
    if (!loaded) {
        return 2;
    }
    anthesis::app::AppState state(anthesis::app::preset_document(*loaded, model.preset_path));
    if (!model.preset_path.empty()) {
        if (const std::string unlisted = state.recent.add(model.preset_path); !unlisted.empty()) {
            state.say(unlisted, true);
        }
    }
    if (!scene_path.empty()) {
        // A scene that cannot be read is reported in the panel; the flower stays.
        anthesis::app::open_scene(state, scene_path, model.overrides);
        if (!state.is_scene()) {
            std::fprintf(stderr, "anthesis: %s\n", state.message.c_str());
        }
    }
    // Unsaved edits a run that ended without quitting (a crash, a kill) left behind.
    {
        std::string problems;
        state.recovered = anthesis::app::find_recovery(anthesis::app::state_dir(), problems);
        if (!problems.empty()) {
            std::fprintf(stderr, "anthesis: a recovery file could not be read: %s\n",
                         problems.c_str());
        }
        if (state.recovered) {
            std::fprintf(stderr,
                         "anthesis: unsaved edits of %s from a run that did not end cleanly "
                         "are in %s\n",
                         state.recovered->doc.path.empty() ? "an unnamed document"
                                                           : state.recovered->doc.path.c_str(),
                         state.recovered->file.c_str());
            if (restore) {
                anthesis::app::restore_recovered(state);
            }
        }
    }
    if (!start_frame.empty()) {
        std::string error;
        const int frame = anthesis::io::parse_frame(start_frame, state.frame_count(), error);
        if (!error.empty()) {
            std::fprintf(stderr, "anthesis: %s\n", error.c_str());
            return 2;
        }
        state.set_frame(frame);
    }
    state.options = anthesis::render::options_from(state.params);
    anthesis::render::apply_look_option(state.options, model.look);
    state.fast_view = !full_view;
    if (!print_hash_frame.empty()) {
        if (!scene_path.empty() && !state.is_scene()) {
            return 2;  // the scene was refused (said above): no hash of the fallback flower
        }
        return anthesis::app::print_hash(state, print_hash_frame);
    }
    state.recovery = std::make_unique<anthesis::app::RecoveryWriter>(
        anthesis::app::state_dir() / ("recovery-" + std::to_string(getpid()) + ".json"));
    state.recovery_version = state.editor.version();
    if (state.editor.dirty()) {  // restored: kept again under this run's name
        state.recovery_version = 0;
    }

    glfwSetErrorCallback(on_glfw_error);
    if (glfwInit() == GLFW_FALSE) {
        std::fprintf(stderr,
                     "anthesis: no display to open a window on (%s); for pictures without a "
                     "display use anthesis-render, e.g. anthesis-render --png petal.png\n",
                     g_glfw_error.empty() ? "GLFW cannot start" : g_glfw_error.c_str());
        return 2;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    // The window single-sampled: the view is multisampled on its own (ViewTarget).
    glfwWindowHint(GLFW_SAMPLES, 0);
    std::string title = title_of(state);
    GLFWwindow* window = glfwCreateWindow(1280, 800, title.c_str(), nullptr, nullptr);
    if (window == nullptr) {
        std::fprintf(stderr, "anthesis: cannot open an OpenGL 3.3 core window (%s)\n",
                     g_glfw_error.c_str());
        glfwTerminate();
        return 1;
    }
    glfwMakeContextCurrent(window);
    keep_libraries_loaded_for_leak_check();  // the GL driver is loaded by now
    glfwSwapInterval(1);
    anthesis::app::install_input(window);  // ours first: the ImGui backend chains to them

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    // The panel layout persists between runs, written by save_layout through atomic_file
    // (ImGui's own saving writes imgui.ini in place: a full disk would leave half of it).
    const std::string ini_path = (anthesis::app::config_dir() / "imgui.ini").string();
    ImGui::GetIO().IniFilename = nullptr;
    try {
        const std::string ini = anthesis::io::read_file(ini_path);
        ImGui::LoadIniSettingsFromMemory(ini.data(), ini.size());
    } catch (const anthesis::io::IoError&) {
        // no layout saved yet: ImGui's defaults
    }
    std::string layout_error;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");

    anthesis::render::Renderer renderer;
    anthesis::render::ImageTarget target;
    anthesis::app::ViewTarget view_target;
    int lowered_steps = 0;               // the coarser petals uploaded for a lowered view (0: none)
    anthesis::render::VeinUpload veins;  // the petals' vein map, grown again on a new shape
    try {
        renderer.init();
    } catch (const anthesis::render::RenderError& e) {
        std::fprintf(stderr, "anthesis: %s\n", e.what());
        return 1;
    }

    state.camera = state.default_camera();
    state.camera_reset_requested = false;

    double last_x = 0, last_y = 0;
    glfwGetCursorPos(window, &last_x, &last_y);
    bool left_was_down = false;
    auto last_frame = Clock::now();
    // The frame-time read-out: where this app frame's time went (frame_stats.hpp).
    using anthesis::app::at;
    using anthesis::app::Stage;
    anthesis::app::StageTimes times{};
    auto frame_start = Clock::now();
    anthesis::app::Benchmark benchmark(benchmark_frames, benchmark_mode);
    benchmark.start(state);

    constexpr double kBusyWait = 1.0 / 30.0, kIdleWait = 0.25;  // s
    bool idle = false;  // the last frame drew nothing new and nothing is moving
    while (glfwWindowShouldClose(window) == GLFW_FALSE) {
        int orbit_frames = 0;
        benchmark.before_frame(state, orbit_frames);
        state.refresh();  // the worker's newest frames
        // Nothing moved in the last frame: sleep until an event, instead of spinning a core
        // the worker could use; at the latest after a 30th of a second while the worker
        // computes (its progress), else a quarter (a tooltip's delay, a still view's full
        // picture). The benchmark measures every frame it can draw.
        if (idle && !benchmark.on()) {
            glfwWaitEventsTimeout(state.status.busy() ? kBusyWait : kIdleWait);
        } else {
            glfwPollEvents();
        }
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();

        const ImGuiIO& io = ImGui::GetIO();
        double x = 0, y = 0;
        glfwGetCursorPos(window, &x, &y);
        int fb_width = 0, fb_height = 0;
        glfwGetFramebufferSize(window, &fb_width, &fb_height);
        int win_width = 0, win_height = 0;
        glfwGetWindowSize(window, &win_width, &win_height);
        anthesis::app::Pointer pointer;
        pointer.x = static_cast<float>(x);
        pointer.y = static_cast<float>(y);
        pointer.dx = static_cast<float>(x - last_x) + 4.0f * static_cast<float>(orbit_frames);
        pointer.dy = static_cast<float>(y - last_y);
        last_x = x;
        last_y = y;
        pointer.left = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
        pointer.pressed = pointer.left && !left_was_down;
        left_was_down = pointer.left;
        pointer.left = pointer.left || orbit_frames > 0;  // the benchmark's orbit
        pointer.right = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
        pointer.shift = glfwGetKey(window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                        glfwGetKey(window, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
        pointer.over_panel = io.WantCaptureMouse && orbit_frames == 0;
        pointer.scroll = anthesis::app::take_scroll();
        const anthesis::app::View view{state.camera, static_cast<float>(std::max(win_width, 1)),
                                       static_cast<float>(std::max(win_height, 1))};
        anthesis::app::interact(state, view, pointer, static_cast<float>(fb_height));
        anthesis::app::apply_input(state, window);
        const auto now = Clock::now();
        state.advance(std::chrono::duration<double>(now - last_frame).count());
        last_frame = now;

        anthesis::app::draw_panel(state);
        anthesis::app::draw_dialogs(state);
        if (state.save_requested) {
            state.save_requested = false;
            anthesis::app::save_document(state);
        }
        if (state.quit) {
            glfwSetWindowShouldClose(window, GLFW_TRUE);
        }
        // A widget let go: the next edit is a step of its own.
        if (!ImGui::IsAnyItemActive()) {
            state.edit_open = false;
        }
        keep_recovery(state);
        state.refresh();  // the edits of this frame, and what the worker published meanwhile
        // Something new uploaded: the view is rendered again.
        bool view_changed = veins.update(renderer, state.params);
        anthesis::render::apply_preset_look(state.options.natural, state.params);
        state.options.petaloid_sepals = state.params.look.petaloid_sepals;
        if (state.job) {
            view_changed = anthesis::app::step_job(state, renderer, target, state.default_camera());
        }
        if (state.render_requested) {
            state.render_requested = false;
            anthesis::app::start_render(state);
        }
        if (std::string error; state.povray.finished(error)) {
            if (error.empty()) {
                anthesis::app::show_render(state);
            } else {
                state.say(error, true);
            }
        }
        // Centre the petal in the part of the window right of the panel.
        state.camera.lens_shift_x =
            fb_width > 0 ? std::min(state.panel_width, 0.5f * fb_width) / fb_width : 0.0f;

        at(times, Stage::Tessellate) = 0.0;
        at(times, Stage::Upload) = 0.0;
        if (state.obstacles_dirty) {  // a scene's obstacles and ground
            const auto t0 = Clock::now();
            renderer.set_obstacles(state.scene().obstacles);
            renderer.set_ground(state.scene().ground);
            state.obstacles_dirty = false;
            at(times, Stage::Upload) += ms_since(t0);
            view_changed = true;
        }
        if (state.geometry_dirty) {  // the frame drawn changed: merge, tessellate, upload
            const auto t0 = Clock::now();
            const anthesis::Flower& flower = state.shown();
            const anthesis::FlowerMesh mesh =
                anthesis::tessellate(flower, state.params.render.tessellation);
            state.tessellate_ms = ms_since(t0);
            at(times, Stage::Tessellate) = state.tessellate_ms;
            state.vertex_count = mesh.vertex_count();
            state.triangle_count = mesh.indices.size() / 3;
            const auto t1 = Clock::now();
            renderer.set_flower(flower, mesh, anthesis::app::snapshot_forces(state.snapshot));
            renderer.set_organs(state.is_scene() && state.snapshot
                                    ? anthesis::render::scene_organs(state.snapshot.setting->scene,
                                                                     *state.snapshot.frame)
                                    : anthesis::render::organs_of(flower, state.params));
            at(times, Stage::Upload) += ms_since(t1);
            state.geometry_dirty = false;
            view_changed = true;
            lowered_steps = 0;  // set_flower let the coarser petals go
        }
        // The petals of a lowered view, with as many fewer steps as its picture is smaller,
        // and fewer still where the petals are small on screen.
        if (const int full = state.params.render.tessellation,
            steps = anthesis::app::kViewLevels[static_cast<std::size_t>(
                                                   view_target.quality().moving_level())]
                        .petal_steps(full,
                                     longest_petal_pixels(state.shown(), state.camera, fb_height));
            steps != full && steps != lowered_steps) {
            const auto t0 = Clock::now();
            renderer.set_lowered_surface(anthesis::tessellate(state.shown(), steps));
            lowered_steps = steps;
            at(times, Stage::Tessellate) += ms_since(t0);
        }
        for (std::size_t k = 0; k < anthesis::render::kForceKinds; ++k) {
            const auto kind = static_cast<anthesis::render::ForceKind>(k);
            state.force_max[k] = renderer.largest_force(kind);
            state.force_cm_per_dyn[k] = renderer.arrow_cm_per_dyn(kind, state.options);
        }
        // Colliding points are red only while detection is on: a frame simulated without it
        // may carry the flags of the frame before.
        state.options.collisions = state.show_colliding && state.detecting();
        // The obstacle selected in the Scene section (what a Shift+drag moves) is lighter.
        state.options.highlight_obstacle = state.move_obstacle ? state.obstacle : -1;
        // The held point, red, with a line to where it is pulled; else the point a press
        // would grab, white. Its number counts the merged flower's petals.
        int first_petal = 0;
        for (int i = 0; i < state.selected && state.snapshot &&
                        i < static_cast<int>(state.snapshot.frame->flowers.size());
             ++i) {
            first_petal += static_cast<int>(
                state.snapshot.frame->flowers[static_cast<std::size_t>(i)].petals.size());
        }
        const int offset = first_petal * anthesis::kPatchPoints;
        if (state.drag) {
            state.options.highlight_point =
                offset + state.drag->petal * anthesis::kPatchPoints + state.drag->point;
            state.options.highlight_colour = glm::vec3(1.0f, 0.25f, 0.25f);
            state.options.show_drag_target = true;
            state.options.drag_target = state.drag->target;
        } else {
            state.options.highlight_point = state.hover_point < 0 ? -1 : offset + state.hover_point;
            state.options.highlight_colour = glm::vec3(1.0f, 1.0f, 1.0f);
            state.options.show_drag_target = false;
        }
        if (const std::string next = title_of(state); next != title) {
            title = next;
            glfwSetWindowTitle(window, title.c_str());
        }
        if (state.camera_reset_requested) {
            state.camera = state.default_camera();
            state.camera_reset_requested = false;
        }
        if (state.frame_requested) {  // the frame shown, with any obstacles
            state.camera.frame(renderer.bounds());
            state.frame_requested = false;
        }

        // What the worker computed meanwhile, beside this frame (not part of its time).
        state.take_cost(at(times, Stage::Simulate), at(times, Stage::Avoid));

        ImGui::Render();
        if (ImGui::GetIO().WantSaveIniSettings) {
            save_layout(state, ini_path, layout_error);
        }
        // Draw: the GL calls of the view and the panel until glFinish returns, as llvmpipe
        // (and any driver) does the work only when the commands are flushed.
        const auto draw_start = Clock::now();
        view_target.set_adaptive(state.fast_view);
        if (state.screenshot_requested) {
            view_target.request_full();  // what the view looks like when still
        }
        const bool held = pointer.left || pointer.right || ImGui::IsAnyItemActive();
        view_target.draw(renderer, state.camera, fb_width, fb_height, state.options, view_changed,
                         held);
        state.view_level = view_target.quality().shown_level();
        idle = !view_target.rendered_last() && !state.playing && !state.job && !held &&
               !state.povray.running();
        if (state.screenshot_requested) {  // the view as it is, without the panel
            state.screenshot_requested = false;
            char name[96];
            const std::time_t now_t = std::time(nullptr);
            std::strftime(name, sizeof name, "anthesis-%Y%m%d-%H%M%S", std::localtime(&now_t));
            const std::string path =
                std::string(name) + "-frame" + std::to_string(state.shown_index()) + ".png";
            try {
                anthesis::io::write_png(
                    path, anthesis::render::ImageTarget::read_back(fb_width, fb_height));
                state.say("Screenshot saved to " + path);
            } catch (const anthesis::io::IoError& e) {
                state.say(e.what(), true);
            }
        }
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        glFinish();
        at(times, Stage::Draw) = ms_since(draw_start);
        const auto swap_start = Clock::now();
        glfwSwapBuffers(window);
        at(times, Stage::Swap) = ms_since(swap_start);

        const auto frame_end = Clock::now();
        at(times, Stage::Frame) =
            std::chrono::duration<double, std::milli>(frame_end - frame_start).count();
        frame_start = frame_end;
        double staged = 0.0;  // the window's own stages (the worker's run beside them)
        for (Stage s : {Stage::Tessellate, Stage::Upload, Stage::Draw, Stage::Swap}) {
            staged += at(times, s);
        }
        at(times, Stage::Other) = std::max(0.0, at(times, Stage::Frame) - staged);
        state.stages.add(times);
        state.stage_means = state.stages.totals();
        if (benchmark.after_frame(state, times, fb_width, fb_height, view_target.quality())) {
            glfwSetWindowShouldClose(window, GLFW_TRUE);
        }
    }

    state.job.reset();
    state.povray.cancel();
    // Quitting with the edits saved or let go: no recovery file is left.
    state.recovery->discard();
    state.recovery->flush();
    if (state.render_texture != 0) {
        glDeleteTextures(1, &state.render_texture);
    }
    view_target.release();
    renderer.shutdown();
    save_layout(state, ini_path, layout_error);
    if (!layout_error.empty()) {
        std::fprintf(stderr, "anthesis: %s\n", layout_error.c_str());
    }
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return 0;
}
