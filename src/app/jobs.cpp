#include "app/jobs.hpp"

#include "io/exporters.hpp"
#include "io/frame_pattern.hpp"
#include "io/pov_writer.hpp"
#include "render/gl.hpp"
#include "render/view_setup.hpp"

#include <stb/stb_image.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

namespace anthesis::app {

std::vector<PetalForces> snapshot_forces(const FrameSnapshot& snapshot) {
    if (!snapshot) {
        return {};
    }
    const RunSetting& s = *snapshot.setting;
    return scene_forces(s.runs, s.growth, s.push, *snapshot.frame);
}

namespace {

// The glTF job: each frame recorded as the worker publishes it (as many as fit in a slice of
// the window's frame), then the file encoded on a thread of its own and written whole.
bool step_gltf(AppState& state, Job& job, const render::Camera& camera) {
    SimWorker& worker = state.editor.worker();
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(25);
    while (job.next <= job.last && worker.ready(job.next) &&
           std::chrono::steady_clock::now() < until) {
        if (job.next % job.gltf_step == 0 || job.next == job.last) {
            const FrameSnapshot shot = worker.frame(job.next);
            const Flower flower = merged(shot.setting->scene, *shot.frame);
            const std::vector<std::string> names = state.is_scene()
                                                       ? render::scene_petal_names(*shot.frame)
                                                       : std::vector<std::string>{};
            const FlowerMesh mesh = tessellate(flower, state.params.render.tessellation);
            const double time = job.next * state.scene().interval;
            if (state.is_scene()) {  // each flower's organs apart
                job.gltf->add(flower, mesh,
                              render::scene_organs_each(shot.setting->scene, *shot.frame), time,
                              names);
            } else {
                job.gltf->add(flower, mesh, render::organs_of(flower, state.params), time, names);
            }
        }
        ++job.next;
    }
    if (job.next <= job.last) {
        return false;
    }
    if (!job.encoding) {
        job.encoding = std::make_unique<GltfEncoding>();
        GltfEncoding* e = job.encoding.get();
        e->keyframes = job.gltf->keyframes();
        io::GltfModel model = job.gltf->finish(render::gltf_camera(camera, job.width, job.height));
        e->organs = model.parts.size();
        e->bytes = std::async(std::launch::async, [e, model = std::move(model)] {
            return io::gltf_bytes(model, &e->report, [e](std::size_t done, std::size_t of) {
                e->done = done;
                e->of = of;
                return !e->cancel;
            });
        });
        return false;
    }
    if (job.encoding->bytes.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
        return false;
    }
    const std::string bytes = job.encoding->bytes.get();  // throws what the encoding threw
    job.gltf_file->write(bytes);
    job.gltf_file->commit();
    char line[200];
    std::snprintf(line, sizeof line, ": %zu keyframes, %zu organs, %.1f MB",
                  job.encoding->keyframes, job.encoding->organs,
                  static_cast<double>(bytes.size()) / 1e6);
    const std::string path = job.path;
    state.job.reset();
    state.say("Wrote " + path + line);
    return false;
}

}  // namespace

bool step_job(AppState& state, render::Renderer& renderer, render::ImageTarget& target,
              const render::Camera& camera) {
    using Kind = Job::Kind;
    Job& job = *state.job;
    SimWorker& worker = state.editor.worker();
    bool drew = false;
    try {
        // Every frame of the job is the worker's: wait for the next (the window stays live
        // and shows "computing").
        worker.show(job.next);
        if (job.kind == Kind::GenerateFrames) {
            while (job.next <= job.last && worker.ready(job.next)) {
                ++job.next;
            }
        } else if (job.kind == Kind::Gltf) {
            drew = step_gltf(state, job, camera);
        } else if (worker.ready(job.next)) {
            const FrameSnapshot shot = worker.frame(job.next);
            const Flower flower = merged(shot.setting->scene, *shot.frame);
            renderer.set_flower(flower, tessellate(flower, state.params.render.tessellation),
                                snapshot_forces(shot));
            renderer.set_organs(state.is_scene()
                                    ? render::scene_organs(shot.setting->scene, *shot.frame)
                                    : render::organs_of(flower, state.params));
            const io::Image image =
                target.render(renderer, camera, state.options, job.width, job.height);
            if (job.kind == Kind::Gif) {
                if (!job.gif) {
                    job.gif = std::make_unique<io::GifWriter>(job.path, job.width, job.height,
                                                              state.scene().interval);
                }
                job.gif->add(image);
            } else {
                const std::string path = io::frame_path(job.path, job.next);
                const auto folder = std::filesystem::path(path).parent_path();
                if (!folder.empty()) {
                    std::filesystem::create_directories(folder);
                }
                io::write_png(path, image);
            }
            ++job.next;
            state.geometry_dirty = true;  // the view shows the current frame again
            drew = true;
        }
        if (!state.sim_error().empty() && job.next >= state.computed_frames() &&
            job.next <= job.last) {
            throw std::runtime_error("stopped at frame " + std::to_string(job.next) + ": " +
                                     state.sim_error());
        }
        if (job.next > job.last && job.kind != Kind::Gltf) {
            if (job.gif) {
                job.gif->finish();
            }
            const Kind kind = job.kind;
            const std::string path = job.path;
            state.job.reset();
            if (kind == Kind::GenerateFrames) {
                state.say("All frames generated; playing them one by one");
                state.set_frame(0);
                state.playing = true;
            } else {
                state.say(std::string(kind == Kind::Gif ? "Wrote " : "Wrote frames ") + path);
            }
        }
    } catch (const std::exception& e) {
        state.job.reset();
        state.say(e.what(), true);
    }
    return drew;
}

// Writes the current frame's POV-Ray scene, seen as the window sees it, and starts POV-Ray.
void start_render(AppState& state) {
    if (state.povray.running()) {
        return;
    }
    const std::string base = "anthesis-frame" + std::to_string(state.frame);
    render::Camera camera = state.camera;
    camera.lens_shift_x = 0.0f;
    try {
        const render::PetalMarks marks = render::petal_marks(state.params);
        io::write_pov(base + ".pov", state.shown(),
                      render::pov_camera(camera, state.export_width, state.export_height),
                      render::pov_colours(state.options), state.scene().obstacles,
                      render::pov_natural(state.options,
                                          state.is_scene() && state.snapshot
                                              ? render::scene_organs(state.snapshot.setting->scene,
                                                                     *state.snapshot.frame)
                                              : render::organs_of(state.shown(), state.params),
                                          &marks, state.scene().ground));
    } catch (const io::IoError& e) {
        state.say(e.what(), true);
        return;
    }
    const std::string error =
        state.povray.start(base + ".pov", base + ".png", state.export_width, state.export_height);
    if (!error.empty()) {
        state.say(error, true);
    }
}

// Loads POV-Ray's image into a texture and opens the window that shows it.
void show_render(AppState& state) {
    int w = 0, h = 0, channels = 0;
    unsigned char* pixels = stbi_load(state.povray.image().c_str(), &w, &h, &channels, 4);
    if (pixels == nullptr) {
        state.say(state.povray.image() + ": cannot read the rendered image", true);
        return;
    }
    if (state.render_texture == 0) {
        glGenTextures(1, &state.render_texture);
    }
    glBindTexture(GL_TEXTURE_2D, state.render_texture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
    glBindTexture(GL_TEXTURE_2D, 0);
    stbi_image_free(pixels);
    state.render_width = w;
    state.render_height = h;
    state.render_path = state.povray.image();
    state.show_render = true;
    state.say("POV-Ray rendered " + state.render_path);
}

}  // namespace anthesis::app
