// Render tests through OSMesa: the same Renderer the app uses, drawn offscreen.
#include "anthesis/bud_nesting.hpp"
#include "anthesis/simulation.hpp"
#include "cli/offscreen.hpp"
#include "io/preset.hpp"
#include "io/scene.hpp"
#include "render/view_setup.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace {

struct Counts {
    int background = 0;
    int petal = 0;   // warm petal colours: red channel dominant
    int net = 0;     // the control net's cyan
    int marker = 0;  // the control points' yellow
};

bool near(const std::uint8_t* px, int r, int g, int b, int tol) {
    return std::abs(px[0] - r) <= tol && std::abs(px[1] - g) <= tol && std::abs(px[2] - b) <= tol;
}

// The plain look, whose flat background and two-colour petals these cases count pixels by.
anthesis::render::RenderOptions plain() {
    anthesis::render::RenderOptions o;
    o.look = anthesis::render::Look::Plain;
    return o;
}

Counts classify(const anthesis::io::Image& image, const anthesis::render::RenderOptions& o) {
    const int br = static_cast<int>(o.background.r * 255 + 0.5f),
              bg = static_cast<int>(o.background.g * 255 + 0.5f),
              bb = static_cast<int>(o.background.b * 255 + 0.5f);
    Counts c;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const std::uint8_t* px = image.pixel(x, y);
            if (near(px, br, bg, bb, 2)) {
                ++c.background;
            } else if (px[2] > px[0] + 60 && px[1] > px[0] + 40) {
                ++c.net;
            } else if (px[0] > 200 && px[1] > 150 && px[2] < 90) {
                ++c.marker;
            } else if (px[0] >= px[1] && px[0] >= px[2] && px[0] > 60) {
                ++c.petal;
            }
        }
    }
    return c;
}

// The default preset, uploaded to a fresh offscreen context, seen by the default camera.
struct Scene {
    anthesis::Parameters params = anthesis::io::load_preset("");
    anthesis::Flower flower = anthesis::make_flower(params);
    anthesis::FlowerMesh mesh = anthesis::tessellate(flower, params.render.tessellation);
    anthesis::render::Camera camera = anthesis::render::default_camera(flower);
    anthesis::render::OffscreenContext context;

    Scene() { context.renderer().set_flower(flower, mesh); }

    anthesis::io::Image render(const anthesis::render::RenderOptions& options, int w, int h) {
        return context.render(camera, options, w, h);
    }
};

}  // namespace

TEST_CASE("render: the default petal fills a plausible share of the frame") {
    Scene scene;
    const anthesis::render::RenderOptions options = plain();
    const auto image = scene.render(options, 320, 240);
    REQUIRE(image.width == 320);
    REQUIRE(image.rgba.size() == 320u * 240u * 4u);
    const Counts c = classify(image, options);
    const double total = 320.0 * 240.0;
    INFO("petal " << c.petal << ", background " << c.background << ", net " << c.net);
    CHECK(c.petal / total > 0.08);
    CHECK(c.petal / total < 0.7);
    CHECK(c.net == 0);
    // The corners are background.
    const anthesis::io::Image& im = image;
    for (auto [x, y] : {std::pair{0, 0}, {319, 0}, {0, 239}, {319, 239}}) {
        CHECK(near(im.pixel(x, y), 33, 36, 43, 2));
    }
    // The petal's colour runs from base to tip: its top half is pinker (less green) than
    // its bottom half.
    double g_top = 0, g_bottom = 0;
    int n_top = 0, n_bottom = 0;
    for (int y = 0; y < 240; ++y) {
        for (int x = 0; x < 320; ++x) {
            const auto* px = im.pixel(x, y);
            if (near(px, 33, 36, 43, 2)) {
                continue;
            }
            const double ratio = static_cast<double>(px[1]) / std::max<int>(px[0], 1);
            (y < 120 ? g_top : g_bottom) += ratio;
            (y < 120 ? n_top : n_bottom) += 1;
        }
    }
    REQUIRE(n_top > 0);
    REQUIRE(n_bottom > 0);
    CHECK(g_top / n_top < g_bottom / n_bottom - 0.1);
}

TEST_CASE("render: turning on the control net adds line pixels, markers add points") {
    Scene scene;
    anthesis::render::RenderOptions options = plain();
    const Counts plain = classify(scene.render(options, 320, 240), options);
    options.control_net = true;
    const Counts with_net = classify(scene.render(options, 320, 240), options);
    options.control_net = false;
    options.control_points = true;
    const Counts with_points = classify(scene.render(options, 320, 240), options);
    INFO("net pixels " << with_net.net << ", marker pixels " << with_points.marker);
    CHECK(plain.net == 0);
    CHECK(with_net.net > 300);
    CHECK(with_points.marker > plain.marker + 200);
}

TEST_CASE("render: the same context renders several sizes and refuses bad ones") {
    Scene scene;
    const anthesis::render::RenderOptions options = plain();
    const auto small = scene.render(options, 64, 48);
    const auto large = scene.render(options, 200, 150);
    CHECK(small.width == 64);
    CHECK(large.height == 150);
    CHECK_THROWS_WITH(scene.render(options, 0, 10), Catch::Contains("outside 1x1"));
}

namespace {

// Columns that hold anything but background: the silhouette's width in pixels.
int silhouette_width(const anthesis::io::Image& image) {
    int width = 0;
    for (int x = 0; x < image.width; ++x) {
        for (int y = 0; y < image.height; ++y) {
            if (!near(image.pixel(x, y), 33, 36, 43, 2)) {
                ++width;
                break;
            }
        }
    }
    return width;
}

// Seed pixels: the head's golden brown, darker and less red than the petals.
int seed_pixels(const anthesis::io::Image& image) {
    int n = 0;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            const std::uint8_t* px = image.pixel(x, y);
            n += px[0] > 80 && px[0] < 215 && px[1] > 40 && px[1] < 0.8 * px[0] &&
                 px[2] < 0.45 * px[0];
        }
    }
    return n;
}

}  // namespace

TEST_CASE("render: the bud is narrower than the open flower, whose seeds show") {
    anthesis::Simulation sim(anthesis::io::load_preset(""));
    const anthesis::render::Camera camera = anthesis::render::default_camera(sim);
    anthesis::render::OffscreenContext context;
    const anthesis::render::RenderOptions options = plain();
    auto draw = [&](int frame) {
        const anthesis::Flower& f = sim.frame(frame);
        context.renderer().set_flower(f, anthesis::tessellate(f, 16));
        return context.render(camera, options, 320, 240);
    };
    const auto bud = draw(0);
    const auto open = draw(239);
    const int bud_width = silhouette_width(bud), open_width = silhouette_width(open);
    INFO("bud " << bud_width << " px wide, open " << open_width << " px");
    CHECK(open_width > 3 * bud_width);
    CHECK(seed_pixels(open) > 150);
    CHECK(seed_pixels(open) > 4 * seed_pixels(bud));
}

TEST_CASE("render: Show forces draws an arrow colour per force kind, only when asked") {
    const anthesis::Parameters params = anthesis::io::load_preset("");
    anthesis::Simulation sim(params);
    const anthesis::Flower& flower = sim.frame(120);
    REQUIRE(flower.physics);
    anthesis::render::OffscreenContext context;
    context.renderer().set_flower(flower, anthesis::tessellate(flower, 16),
                                  anthesis::flower_forces(params, sim.growth(), flower));
    const anthesis::render::Camera camera = anthesis::render::default_camera(flower);
    anthesis::render::RenderOptions options = plain();
    options.surface = false;
    auto count = [&](const anthesis::io::Image& image, const glm::vec3& colour) {
        int n = 0;
        for (int y = 0; y < image.height; ++y) {
            for (int x = 0; x < image.width; ++x) {
                n += near(image.pixel(x, y), static_cast<int>(colour.r * 255),
                          static_cast<int>(colour.g * 255), static_cast<int>(colour.b * 255), 40);
            }
        }
        return n;
    };
    const anthesis::io::Image plain = context.render(camera, options, 320, 240);
    options.forces = true;
    const anthesis::io::Image arrows = context.render(camera, options, 320, 240);
    using anthesis::render::ForceKind;
    for (ForceKind kind : {ForceKind::Length, ForceKind::Width, ForceKind::Curvature,
                           ForceKind::Opening, ForceKind::Gravity}) {
        const glm::vec3 c = options.force_colours[static_cast<std::size_t>(kind)];
        INFO(anthesis::render::kForceKindNames[static_cast<std::size_t>(kind)]);
        CHECK(count(plain, c) == 0);
        CHECK(count(arrows, c) > 30);
    }
    // No pull without a drag.
    CHECK(count(arrows, options.force_colours[static_cast<std::size_t>(ForceKind::Pull)]) < 5);
}

TEST_CASE("render: colliding regions are drawn red, only with collisions on") {
    const anthesis::Parameters params = anthesis::io::load_preset("");
    anthesis::Simulation sim(params);
    anthesis::Flower flower = sim.frame(200);
    for (auto& petal : flower.petals) {
        petal.colliding[9] = petal.colliding[10] = true;  // the middle of every petal
    }
    anthesis::render::OffscreenContext context;
    context.renderer().set_flower(flower, anthesis::tessellate(flower, 16));
    const anthesis::render::Camera camera = anthesis::render::default_camera(flower);
    anthesis::render::RenderOptions options = plain();
    auto red = [&](const anthesis::io::Image& image) {
        int n = 0;
        for (int y = 0; y < image.height; ++y) {
            for (int x = 0; x < image.width; ++x) {
                n += near(image.pixel(x, y), 255, 31, 26, 30);
            }
        }
        return n;
    };
    options.collisions = false;
    const int off = red(context.render(camera, options, 320, 240));
    options.collisions = true;
    const int on = red(context.render(camera, options, 320, 240));
    INFO("red pixels: " << off << " off, " << on << " on");
    CHECK(off == 0);
    CHECK(on > 300);
}

namespace {

// An obstacle's grey (RenderOptions::obstacle_colour, lit): the channels close together,
// blue a little ahead of red, brighter than the background.
bool obstacle_grey(const std::uint8_t* px) {
    const int hi = std::max({px[0], px[1], px[2]}), lo = std::min({px[0], px[1], px[2]});
    return hi > 60 && hi - lo <= 0.14 * hi + 6 && px[2] + 4 >= px[0] && !near(px, 33, 36, 43, 6);
}

// Where a world point lands in a width × height image, in pixels (y down).
glm::vec2 to_pixel(const anthesis::render::Camera& camera, const anthesis::Vec3& p, int w, int h) {
    const glm::vec4 c = camera.projection(static_cast<float>(w) / static_cast<float>(h)) *
                        camera.view() *
                        glm::vec4(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                  static_cast<float>(p.z()), 1.0f);
    return {(c.x / c.w + 1.0f) * 0.5f * static_cast<float>(w),
            (1.0f - c.y / c.w) * 0.5f * static_cast<float>(h)};
}

}  // namespace

TEST_CASE("render: a sphere obstacle is a grey disc where it stands, and is framed") {
    const anthesis::Parameters params = anthesis::io::load_preset("");
    const anthesis::Flower flower = anthesis::make_flower(params);
    anthesis::render::OffscreenContext context;
    anthesis::render::Renderer& renderer = context.renderer();
    renderer.set_flower(flower, anthesis::tessellate(flower, 16));
    anthesis::Obstacle sphere;
    sphere.centre = anthesis::Vec3(5.0, -1.0, 1.0);
    sphere.radius = 1.2;
    renderer.set_obstacles({sphere});
    // The renderer's bounds, which cameras frame, hold the flower and the sphere.
    CHECK(renderer.bounds().contains(sphere.bounds()));
    CHECK(renderer.bounds().contains(flower.bounds()));
    anthesis::render::Camera camera;
    camera.frame(renderer.bounds());
    const anthesis::render::RenderOptions options = plain();
    const int w = 320, h = 240;
    const anthesis::io::Image image = context.render(camera, options, w, h);

    // The sphere's outline: its centre and a point on its rim facing the camera, in pixels.
    const glm::vec2 centre = to_pixel(camera, sphere.centre, w, h);
    const glm::vec3 eye = camera.eye();
    const anthesis::Vec3 to_eye =
        (anthesis::Vec3(eye.x, eye.y, eye.z) - sphere.centre).normalized();
    const anthesis::Vec3 across = to_eye.cross(anthesis::Vec3::UnitZ()).normalized();
    const float radius =
        glm::length(to_pixel(camera, sphere.centre + sphere.radius * across, w, h) - centre);
    INFO("sphere at pixel " << centre.x << ", " << centre.y << ", radius " << radius << " px");
    REQUIRE(radius > 10.0f);
    REQUIRE(centre.x > radius);
    REQUIRE(centre.x < w - radius);
    int inside = 0, inside_grey = 0, outside_grey = 0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const float d = glm::length(glm::vec2(x + 0.5f, y + 0.5f) - centre);
            const bool grey = obstacle_grey(image.pixel(x, y));
            if (d < 0.9f * radius) {
                ++inside;
                inside_grey += grey;
            } else if (d > 1.15f * radius) {
                outside_grey += grey;
            }
        }
    }
    INFO(inside_grey << " of " << inside << " px inside grey, " << outside_grey << " outside");
    CHECK(obstacle_grey(image.pixel(static_cast<int>(centre.x), static_cast<int>(centre.y))));
    CHECK(inside_grey > 0.95 * inside);
    CHECK(outside_grey < 0.02 * inside);
    // The flower is still drawn beside it.
    CHECK(classify(image, options).petal > 300);

    // An empty list takes the sphere away.
    renderer.set_obstacles({});
    const anthesis::io::Image none = context.render(camera, options, w, h);
    int grey_left = 0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            grey_left += obstacle_grey(none.pixel(x, y));
        }
    }
    CHECK(grey_left < 0.02 * inside);
}

TEST_CASE("render: a box obstacle turns by its yaw, the ground a grey square under all") {
    anthesis::render::OffscreenContext context;
    anthesis::render::Renderer& renderer = context.renderer();
    renderer.set_flower(anthesis::Flower{}, anthesis::FlowerMesh{});
    anthesis::Obstacle box;
    box.shape = anthesis::ObstacleShape::Box;
    box.half = anthesis::Vec3(2.0, 2.0, 0.5);
    anthesis::render::Camera camera;  // looking straight down on it
    camera.pitch_deg = 89.0f;
    camera.yaw_deg = 0.0f;
    camera.distance = 20.0f;
    const anthesis::render::RenderOptions options = plain();
    auto grey_width = [&](double yaw) {  // the widest row of grey, in pixels
        box.yaw_deg = yaw;
        renderer.set_obstacles({box});
        const anthesis::io::Image image = context.render(camera, options, 240, 240);
        int widest = 0;
        for (int y = 0; y < image.height; ++y) {
            int row = 0;
            for (int x = 0; x < image.width; ++x) {
                row += obstacle_grey(image.pixel(x, y));
            }
            widest = std::max(widest, row);
        }
        return widest;
    };
    const int square = grey_width(0.0), turned = grey_width(45.0);
    INFO("widest grey row: " << square << " px square on, " << turned << " px at 45 deg");
    REQUIRE(square > 20);
    CHECK(turned == Approx(std::sqrt(2.0) * square).epsilon(0.08));

    // The ground: the lit ground grey over much of the view, and none when it is off.
    auto ground_pixels = [&](bool on) {
        renderer.set_obstacles({});
        anthesis::Ground ground;
        ground.enabled = on;
        ground.height = -1.0;
        renderer.set_ground(ground);
        anthesis::render::Camera side;
        side.frame(anthesis::Box3(anthesis::Vec3(-3, -3, -1), anthesis::Vec3(3, 3, 1)));
        const anthesis::io::Image image = context.render(side, options, 240, 180);
        int n = 0;
        for (int y = 0; y < image.height; ++y) {
            for (int x = 0; x < image.width; ++x) {
                n += obstacle_grey(image.pixel(x, y));
            }
        }
        return n;
    };
    const int off = ground_pixels(false), on = ground_pixels(true);
    INFO("ground grey px: " << off << " off, " << on << " on");
    CHECK(off == 0);
    CHECK(on > 0.3 * 240 * 180);
}

TEST_CASE("render: a seed is drawn at the coarsest sphere whose outline is within the error") {
    using anthesis::render::kSeedDetails;
    using anthesis::render::seed_detail_for;
    using anthesis::render::sphere_outline_error;
    const int coarsest = static_cast<int>(kSeedDetails.size()) - 1;
    int last = coarsest;
    for (float r = 0.25f; r < 64.0f; r *= 1.1f) {
        const int level = seed_detail_for(r);
        INFO("radius " << r << " px: level " << level);
        CHECK(level <= last);  // larger seeds never coarser
        last = level;
        if (level > 0) {
            CHECK(r * sphere_outline_error(kSeedDetails[static_cast<std::size_t>(level)]) <=
                  anthesis::render::kSeedOutlineError);
        }
        if (level < coarsest) {  // the next coarser one would show
            CHECK(r * sphere_outline_error(kSeedDetails[static_cast<std::size_t>(level + 1)]) >
                  anthesis::render::kSeedOutlineError);
        }
    }
    CHECK(seed_detail_for(0.5f) == coarsest);
    CHECK(seed_detail_for(std::numeric_limits<float>::infinity()) == 0);  // the eye among seeds

    // The open flower: zoomed in on its head, its seeds finer than from four times as far,
    // where they are still drawn.
    anthesis::Simulation sim(anthesis::io::load_preset(""));
    anthesis::render::Camera camera = anthesis::render::default_camera(sim);
    anthesis::render::OffscreenContext context;
    const anthesis::Flower& open = sim.frame(239);
    context.renderer().set_flower(open, anthesis::tessellate(open, 16));
    camera.distance *= 0.25f;
    const auto near_image = context.render(camera, {}, 640, 480);
    const int near_level = context.renderer().seed_detail();
    camera.distance *= 4.0f;
    const auto far_image = context.render(camera, {}, 640, 480);
    const int far_level = context.renderer().seed_detail();
    INFO("near level " << near_level << ", far level " << far_level);
    CHECK(far_level > near_level);
    CHECK(seed_pixels(far_image) > 0);
    CHECK(seed_pixels(far_image) < seed_pixels(near_image));
}

TEST_CASE("render: a lowered surface draws the coarser mesh until the next flower") {
    anthesis::Simulation sim(anthesis::io::load_preset(""));
    const anthesis::render::Camera camera = anthesis::render::default_camera(sim);
    anthesis::render::OffscreenContext context;
    const anthesis::Flower& open = sim.frame(239);
    const auto full_mesh = anthesis::tessellate(open, 32);
    context.renderer().set_flower(open, full_mesh);
    anthesis::render::RenderOptions options = plain();
    const auto full = context.render(camera, options, 320, 240);
    options.lowered_surface = true;
    // Asked for with none given: the full mesh.
    CHECK(context.render(camera, options, 320, 240).rgba == full.rgba);
    context.renderer().set_lowered_surface(anthesis::tessellate(open, 4));
    const auto coarse = context.render(camera, options, 320, 240);
    CHECK(coarse.rgba != full.rgba);
    // The same petals: their outlines within a few pixels.
    const int full_width = silhouette_width(full), coarse_width = silhouette_width(coarse);
    INFO("full " << full_width << " px wide, coarse " << coarse_width);
    CHECK(std::abs(full_width - coarse_width) <= 4);
    // A new flower lets the coarser mesh go.
    context.renderer().set_flower(open, full_mesh);
    CHECK(context.render(camera, options, 320, 240).rgba == full.rgba);
}

// ---- the natural look ----------------------------------------------------------------------

namespace {

double luminance(const std::uint8_t* px) {
    return 0.2126 * px[0] + 0.7152 * px[1] + 0.0722 * px[2];
}

// The mean luminance of the pixels within `radius` of a point.
double mean_luminance(const anthesis::io::Image& image, glm::vec2 at, float radius) {
    double sum = 0.0;
    int n = 0;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            if (glm::length(glm::vec2(x + 0.5f, y + 0.5f) - at) <= radius) {
                sum += luminance(image.pixel(x, y));
                ++n;
            }
        }
    }
    return n > 0 ? sum / n : -1.0;
}

}  // namespace

namespace {

// The natural look on a blue ground and sky, and no shadows: what the cases count (an
// organ's green, a petal's colours) is then only the flower's.
void blue_setting(anthesis::render::RenderOptions& options) {
    options.natural.shadow_size = 0;
    options.natural.ground = glm::vec3(0.0f, 0.0f, 1.0f);
    options.natural.sky_horizon = glm::vec3(0.0f, 0.0f, 1.0f);
    options.natural.sky_zenith = glm::vec3(0.0f, 0.0f, 1.0f);
}

// A view of the ground round the open flower's shadow: where the sun casts the flower's
// centre c onto the ground, q = c − sun·(c.z − g)/sun.z, and a lit point farther out, both
// well inside a 320×240 picture seen from 70° up.
struct ShadowView {
    static constexpr int w = 320, h = 240;
    anthesis::render::Camera camera;
    glm::vec2 at_shade, at_lit;  // their pixels

    ShadowView(const anthesis::Flower& open, const anthesis::render::RenderOptions& options) {
        const float ground = options.natural.ground_height;
        const anthesis::Vec3 c = open.bounds().center();
        const glm::vec3 sun = anthesis::render::sun_direction(options.natural);
        const double drop = (c.z() - ground) / sun.z;
        const anthesis::Vec3 shade(c.x() - sun.x * drop, c.y() - sun.y * drop, ground);
        const anthesis::Vec3 lit(shade.x() + 0.6 * (shade.x() - c.x()),
                                 shade.y() + 0.6 * (shade.y() - c.y()), ground);
        camera.frame(anthesis::Box3(
            anthesis::Vec3(std::min(c.x(), lit.x()) - 3, std::min(c.y(), lit.y()) - 3, ground),
            anthesis::Vec3(std::max(c.x(), lit.x()) + 3, std::max(c.y(), lit.y()) + 3, c.z())));
        camera.pitch_deg = 70.0f;
        at_shade = to_pixel(camera, shade, w, h);
        at_lit = to_pixel(camera, lit, w, h);
        INFO("shadow at pixel " << at_shade.x << ", " << at_shade.y << "; lit ground at "
                                << at_lit.x << ", " << at_lit.y);
        REQUIRE(at_shade.x > 10);
        REQUIRE(at_shade.x < w - 10);
        REQUIRE(at_shade.y > 10);
        REQUIRE(at_shade.y < h - 10);
    }
};

}  // namespace

TEST_CASE("render: natural look: the ground in the flower's shadow is darker than the lit ground") {
    anthesis::Simulation sim(anthesis::io::load_preset(""));
    const anthesis::Flower& open = sim.frame(239);
    anthesis::render::OffscreenContext context;
    anthesis::render::Renderer& renderer = context.renderer();
    const anthesis::render::RenderOptions options;  // natural, with shadows
    REQUIRE(options.look == anthesis::render::Look::Natural);
    const ShadowView view(open, options);
    const auto& [camera, at_shade, at_lit] = view;
    const int w = ShadowView::w, h = ShadowView::h;

    renderer.set_flower(open, anthesis::tessellate(open, 16));
    const anthesis::io::Image with = context.render(camera, options, w, h);
    // The same view with shadows off: the ground there is as lit as anywhere.
    anthesis::render::RenderOptions no_shadows = options;
    no_shadows.natural.shadow_size = 0;
    const anthesis::io::Image without = context.render(camera, no_shadows, w, h);
    const double shaded = mean_luminance(with, at_shade, 4.0);
    const double unshaded = mean_luminance(without, at_shade, 4.0);
    const double lit_ground = mean_luminance(with, at_lit, 4.0);
    INFO("luminance in the shadow " << shaded << ", there with shadows off " << unshaded
                                    << ", lit ground " << lit_ground);
    CHECK(shaded < 0.8 * unshaded);
    CHECK(shaded < 0.8 * lit_ground);
    CHECK(mean_luminance(without, at_lit, 4.0) == Approx(lit_ground).margin(2.0));
}

TEST_CASE("render: natural look: a petal lit from behind is brighter with translucency") {
    anthesis::Simulation sim(anthesis::io::load_preset(""));
    const anthesis::Flower& open = sim.frame(239);
    anthesis::render::OffscreenContext context;
    context.renderer().set_flower(open, anthesis::tessellate(open, 16));
    anthesis::render::RenderOptions options;
    options.natural.shadow_size = 0;  // the petals' own shadows aside
    // The eye on the side away from the sun, below the petals' upper sides: what it sees of
    // the petals is their outer side, lit through them.
    anthesis::render::Camera camera = anthesis::render::default_camera(open);
    camera.yaw_deg = options.natural.sun_azimuth_deg + 180.0f;
    camera.pitch_deg = -20.0f;
    const int w = 240, h = 180;
    auto petal_light = [&](float translucency) {
        anthesis::render::RenderOptions o = options;
        o.natural.translucency = translucency;
        const anthesis::io::Image image = context.render(camera, o, w, h);
        // What the petals add: the same view without them is the sky and ground alone.
        double sum = 0.0;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                sum += luminance(image.pixel(x, y));
            }
        }
        return sum;
    };
    const double opaque = petal_light(0.0), translucent = petal_light(0.8);
    context.renderer().set_flower(anthesis::Flower{}, anthesis::FlowerMesh{});
    const double empty = petal_light(0.8);
    INFO("light of the view: no flower " << empty << ", opaque petals " << opaque
                                         << ", translucent " << translucent);
    REQUIRE(std::abs(opaque - empty) > 0.01 * empty);  // the petals are in the view
    CHECK(translucent > opaque + 0.25 * std::abs(opaque - empty));
}

TEST_CASE(
    "render: natural look: the same seed gives the same picture, another seed varies the petals") {
    anthesis::Simulation sim(anthesis::io::load_preset(""));
    const anthesis::Flower& open = sim.frame(239);
    const anthesis::render::Camera camera = anthesis::render::default_camera(open);
    anthesis::render::RenderOptions options;
    options.natural.hue_variation = 0.08f;
    auto picture = [&](unsigned seed) {
        anthesis::render::OffscreenContext context;  // a fresh context each time
        context.renderer().set_flower(open, anthesis::tessellate(open, 16));
        anthesis::render::RenderOptions o = options;
        o.natural.variation_seed = seed;
        return context.render(camera, o, 200, 150).rgba;
    };
    const auto a = picture(7), b = picture(7), other = picture(8);
    CHECK(a == b);
    std::size_t differ = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        differ += a[k] != other[k];
    }
    INFO(differ << " bytes differ between seeds 7 and 8");
    CHECK(differ > 200);
}

TEST_CASE("render: natural look: the shadow map is drawn again only when the geometry changes") {
    anthesis::Simulation sim(anthesis::io::load_preset(""));
    anthesis::render::OffscreenContext context;
    anthesis::render::Renderer& renderer = context.renderer();
    const anthesis::Flower& f = sim.frame(100);
    renderer.set_flower(f, anthesis::tessellate(f, 8));
    anthesis::render::Camera camera = anthesis::render::default_camera(f);
    const anthesis::render::RenderOptions options;
    context.render(camera, options, 64, 48);
    const int first = renderer.shadow_renders();
    CHECK(first >= 1);
    camera.orbit(40.0f, 10.0f);  // a new view of the same flower
    context.render(camera, options, 64, 48);
    CHECK(renderer.shadow_renders() == first);
    const anthesis::Flower& g = sim.frame(101);
    renderer.set_flower(g, anthesis::tessellate(g, 8));
    context.render(camera, options, 64, 48);
    CHECK(renderer.shadow_renders() == first + 1);
    anthesis::render::RenderOptions moved = options;  // the sun moves
    moved.natural.sun_azimuth_deg += 30.0f;
    context.render(camera, moved, 64, 48);
    CHECK(renderer.shadow_renders() == first + 2);
}

// The app's lowered view (drawn smaller while it changes): its florets two levels coarser
// than their size asks for and its shadow cast by the coarser petals; the full picture
// after it draws the shadow again from the fine ones and the florets at their own level.
TEST_CASE("render: natural look: a lowered picture takes coarser florets and shadows") {
    const anthesis::Parameters params = anthesis::io::load_preset("");
    anthesis::Simulation sim(params);
    const anthesis::Flower& open = sim.frame(params.animation.frames - 1);
    anthesis::render::OffscreenContext context;
    anthesis::render::Renderer& renderer = context.renderer();
    renderer.set_flower(open, anthesis::tessellate(open, 16));
    const anthesis::render::Organs organs = anthesis::render::organs_of(open, params);
    REQUIRE_FALSE(organs.florets.empty());
    renderer.set_organs(organs);
    renderer.set_lowered_surface(anthesis::tessellate(open, 8));
    const anthesis::render::Camera camera = anthesis::render::default_camera(sim);
    anthesis::render::RenderOptions options = anthesis::render::options_from(params);
    context.render(camera, options, 640, 480);
    const int full = renderer.floret_detail(), shadows = renderer.shadow_renders();
    INFO("florets " << renderer.floret_pixels() << " px, level " << full);
    CHECK(full < 2);
    CHECK(renderer.shadow_map_size() == options.natural.shadow_size);
    options.lowered_surface = true;
    context.render(camera, options, 640, 480);
    CHECK(renderer.floret_pixels() >= 3.0f);  // (smaller ones are caps: the next case)
    CHECK(renderer.floret_detail() == std::min(full + 2, anthesis::kFloretCapDetail - 1));
    CHECK(renderer.shadow_renders() == shadows + 1);  // from the coarser petals
    CHECK(renderer.shadow_map_size() == options.natural.shadow_size / 2);  // and half the side
    context.render(camera, options, 640, 480);
    CHECK(renderer.shadow_renders() == shadows + 1);  // kept while nothing changes
    options.lowered_surface = false;
    context.render(camera, options, 640, 480);
    CHECK(renderer.floret_detail() == full);
    CHECK(renderer.shadow_renders() == shadows + 2);  // from the fine ones again
    CHECK(renderer.shadow_map_size() == options.natural.shadow_size);
}

// The lowered picture's shadow (a map of half the side, one tap of its filter) still falls
// where the full picture's does: the ground under the flower as dark, the lit ground as lit.
TEST_CASE("render: natural look: a lowered picture keeps the flower's shadow on the ground") {
    anthesis::Simulation sim(anthesis::io::load_preset(""));
    const anthesis::Flower& open = sim.frame(239);
    anthesis::render::OffscreenContext context;
    anthesis::render::Renderer& renderer = context.renderer();
    anthesis::render::RenderOptions options;  // natural, with shadows
    const ShadowView view(open, options);
    const auto& [camera, at_shade, at_lit] = view;
    const int w = ShadowView::w, h = ShadowView::h;

    renderer.set_flower(open, anthesis::tessellate(open, 16));
    renderer.set_lowered_surface(anthesis::tessellate(open, 8));
    const anthesis::io::Image full = context.render(camera, options, w, h, 1);
    options.lowered_surface = true;
    const anthesis::io::Image lowered = context.render(camera, options, w, h, 1);
    CHECK(renderer.shadow_map_size() == options.natural.shadow_size / 2);
    const double full_shade = mean_luminance(full, at_shade, 4.0);
    const double lowered_shade = mean_luminance(lowered, at_shade, 4.0);
    const double lowered_lit = mean_luminance(lowered, at_lit, 4.0);
    INFO("luminance in the shadow: full " << full_shade << ", lowered " << lowered_shade
                                          << "; lit ground, lowered " << lowered_lit);
    CHECK(lowered_shade < 0.8 * lowered_lit);
    CHECK(lowered_shade == Approx(full_shade).epsilon(0.1));
    CHECK(lowered_lit == Approx(mean_luminance(full, at_lit, 4.0)).epsilon(0.05));
}

// A lowered picture's florets under 3 pixels across their radius are drawn as caps (one
// triangle each, not 30): the sunflower's and the daisy's discs seen from above in a small
// picture, where the caps keep the disc's colour (the pollen among the lobes, their shade)
// within 8 % of the full picture's.
TEST_CASE("render: natural look: a lowered picture draws florets of a pixel or two as caps") {
    for (const char* name : {"sunflower", "daisy-13"}) {
        INFO(name);
        const anthesis::Parameters params =
            anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/" + name + ".json");
        anthesis::Simulation sim(params);
        const anthesis::Flower& open = sim.frame(params.animation.frames * 3 / 4);
        anthesis::render::OffscreenContext context;
        anthesis::render::Renderer& renderer = context.renderer();
        renderer.set_flower(open, anthesis::tessellate(open, 16));
        renderer.set_lowered_surface(anthesis::tessellate(open, 8));
        renderer.set_organs(anthesis::render::organs_of(open, params));
        anthesis::render::RenderOptions options = anthesis::render::options_from(params);
        anthesis::render::Camera camera = anthesis::render::default_camera(open);
        camera.pitch_deg = 89.5f;
        const int w = 160, h = 160;
        const anthesis::io::Image full = context.render(camera, options, w, h, 1);
        const int full_detail = renderer.floret_detail();
        options.lowered_surface = true;
        const anthesis::io::Image lowered = context.render(camera, options, w, h, 1);
        INFO("florets " << renderer.floret_pixels() << " px");
        REQUIRE(renderer.floret_pixels() < 3.0f);
        CHECK(full_detail == 2);
        CHECK(renderer.floret_detail() == anthesis::kFloretCapDetail);
        // The disc inside 0.8 of the outermost seed: its mean colour in both pictures.
        const anthesis::Vec3 last = open.seeds.back().position;
        const glm::vec2 centre = to_pixel(camera, anthesis::Vec3(0, 0, 0), w, h);
        const float disc =
            0.8f *
            glm::length(
                to_pixel(camera, anthesis::Vec3(std::hypot(last.x(), last.y()), 0, 0), w, h) -
                centre);
        REQUIRE(disc > 8.0f);
        auto mean = [&](const anthesis::io::Image& image) {
            glm::dvec3 sum(0.0);
            int n = 0;
            for (int y = 0; y < h; ++y) {
                for (int x = 0; x < w; ++x) {
                    if (glm::length(glm::vec2(x + 0.5f, y + 0.5f) - centre) < disc) {
                        const std::uint8_t* px = image.pixel(x, y);
                        sum += glm::dvec3(px[0], px[1], px[2]);
                        ++n;
                    }
                }
            }
            return sum / static_cast<double>(n);
        };
        const glm::dvec3 a = mean(full), b = mean(lowered);
        INFO("disc colour full " << a.r << " " << a.g << " " << a.b << ", caps " << b.r << " "
                                 << b.g << " " << b.b);
        for (int c = 0; c < 3; ++c) {
            CHECK(std::fabs(a[c] - b[c]) < 0.08 * std::max(a[c], 40.0));
        }
    }
}

// Seen at a slant, the flat sunflower disc shows the receptacle's top between its florets'
// mouths: the floor (stem.hpp kReceptacleFloor), in the florets' shade, where the
// receptacle's green showed as green lines along the spirals.
TEST_CASE("render: natural look: the sunflower's disc shows no green between its florets") {
    const anthesis::Parameters params =
        anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/sunflower.json");
    anthesis::Simulation sim(params);
    const anthesis::Flower& open = sim.frame(params.animation.frames - 1);
    anthesis::render::OffscreenContext context;
    anthesis::render::Renderer& renderer = context.renderer();
    renderer.set_flower(open, anthesis::tessellate(open, 16));
    const anthesis::render::RenderOptions options = anthesis::render::options_from(params);
    const anthesis::render::Camera camera = anthesis::render::default_camera(open);
    const int w = 640, h = 480;
    anthesis::render::Organs organs = anthesis::render::organs_of(open, params);
    const double outer = std::hypot(open.seeds.back().position.x(), open.seeds.back().position.y());
    // The disc's pixels: points of the head inside 0.85 of the outermost seed.
    std::vector<std::pair<int, int>> disc;
    for (int i = -40; i <= 40; ++i) {
        for (int j = -40; j <= 40; ++j) {
            const double x = 0.85 * outer * i / 40.0, y = 0.85 * outer * j / 40.0;
            if (std::hypot(x, y) <= 0.85 * outer) {
                const glm::vec2 at = to_pixel(camera, anthesis::Vec3(x, y, 0.0), w, h);
                disc.emplace_back(static_cast<int>(at.x), static_cast<int>(at.y));
            }
        }
    }
    std::sort(disc.begin(), disc.end());
    disc.erase(std::unique(disc.begin(), disc.end()), disc.end());
    REQUIRE(disc.size() > 2000);
    auto green = [&](const anthesis::render::Organs& shown) {
        renderer.set_organs(shown);
        const anthesis::io::Image image = context.render(camera, options, w, h);
        int n = 0;
        for (const auto& [x, y] : disc) {
            const std::uint8_t* px = image.pixel(x, y);
            n += px[1] > px[0] + 12 && px[1] > px[2] + 12 ? 1 : 0;
        }
        return n;
    };
    const int with_floor = green(organs);
    organs.receptacle.part.clear();  // all of it the receptacle's green
    const int without = green(organs);
    INFO(disc.size() << " disc pixels: green " << with_floor << " with the floor, " << without
                     << " without");
    CHECK(with_floor * 100 < static_cast<int>(disc.size()));
    CHECK(without > 4 * with_floor + 20);
}

// The sunflower's lanceolate rays, merged to a point at the base, leave wedges between them
// next to the disc. Without the receptacle's skirt (stem.hpp kSkirt) the ground showed in
// them: 2,066 of the 4,960 pixels round the rim (2,498 before the bracts). The ligulate
// shape's strap bases closed them too, but 34 overlapping straps kept collision avoidance
// (K) holding rays back. The skirt, the rim that carries the rays and the inner bracts,
// reaches out under the rays' bases: what shows between them is its green.
TEST_CASE(
    "render: natural look: seen from above, no ground shows between the sunflower's ray bases") {
    const anthesis::Parameters params =
        anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/sunflower.json");
    anthesis::Simulation sim(params);
    const anthesis::Flower& open = sim.frame(params.animation.frames - 1);
    anthesis::render::OffscreenContext context;
    anthesis::render::Renderer& renderer = context.renderer();
    renderer.set_flower(open, anthesis::tessellate(open, 16));
    const anthesis::render::Organs organs = anthesis::render::organs_of(open, params);
    REQUIRE(organs.florets.size() == open.seeds.size());
    renderer.set_organs(organs);
    anthesis::render::RenderOptions options = anthesis::render::options_from(params);
    blue_setting(options);
    anthesis::render::Camera camera = anthesis::render::default_camera(open);
    camera.pitch_deg = 89.5f;
    const int w = 480, h = 480;
    const anthesis::io::Image image = context.render(camera, options, w, h);
    // The disc's rim: the outermost floret's reach from the axis.
    double rim = 0.0;
    for (const anthesis::Floret& f : organs.florets) {
        rim = std::max(rim, std::hypot(f.position.x(), f.position.y()) + f.radius);
    }
    const glm::vec2 centre = to_pixel(camera, anthesis::Vec3(0, 0, 0), w, h);
    const float rim_px = glm::length(to_pixel(camera, anthesis::Vec3(rim, 0, 0), w, h) - centre);
    REQUIRE(rim_px > 30.0f);
    int ring = 0, ground = 0, ground_far = 0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const float r = glm::length(glm::vec2(x + 0.5f, y + 0.5f) - centre) / rim_px;
            const std::uint8_t* px = image.pixel(x, y);
            const bool blue = px[2] > px[0] + 40 && px[2] > px[1] + 40;
            if (r > 1.0f && r < 1.25f) {
                ++ring;
                ground += blue;
            } else if (r > 2.5f) {
                ground_far += blue;
            }
        }
    }
    INFO("rim " << rim_px << " px; " << ground << " ground pixels of " << ring << " round the rim; "
                << ground_far << " far out");
    CHECK(ground == 0);
    CHECK(ground_far > 1000);  // the ground is there, and blue, where nothing covers it
}

TEST_CASE("render: a notched outline shows in the silhouette, where the entire petal is drawn") {
    // One ligulate petal standing upright, seen face on from outside the flower.
    anthesis::Parameters params = anthesis::io::load_preset("");
    params.petal.count = 1;
    params.centre.seeds = 0;
    params.petal.shape = anthesis::PetalShape::Ligulate;
    params.petal.control_points = anthesis::petal_shape(anthesis::PetalShape::Ligulate);
    params.physics.enabled = false;
    auto render = [&](const anthesis::PetalOutline& outline, anthesis::Flower& shown) {
        params.petal.outline = outline;
        shown = anthesis::make_flower(params);
        anthesis::render::OffscreenContext context;
        context.renderer().set_flower(shown, anthesis::tessellate(shown, 32));
        anthesis::render::Camera camera;
        camera.frame(shown.bounds());
        camera.yaw_deg = static_cast<float>(shown.petals[0].base_angle_deg);
        camera.pitch_deg = 0.0f;
        return std::pair{context.render(camera, plain(), 240, 320), camera};
    };
    const anthesis::PetalOutline notched{anthesis::OutlineKind::Notched, 3, 0.2};
    anthesis::Flower flower;
    const auto [cut, camera] = render(notched, flower);
    REQUIRE(flower.petals.size() == 1);
    CHECK(flower.petals[0].outline == notched);
    anthesis::Flower whole_flower;
    const auto [whole, whole_camera] = render(anthesis::PetalOutline{}, whole_flower);
    const anthesis::BezierPatch& patch = flower.petals[0].patch;
    const anthesis::render::RenderOptions o = plain();
    auto background = [&](const anthesis::io::Image& image, const anthesis::render::Camera& cam,
                          double s, double t) {
        const glm::vec2 at = to_pixel(cam, patch.evaluate(s, t), image.width, image.height);
        const std::uint8_t* px = image.pixel(static_cast<int>(at.x), static_cast<int>(at.y));
        return near(px, static_cast<int>(o.background.r * 255 + 0.5f),
                    static_cast<int>(o.background.g * 255 + 0.5f),
                    static_cast<int>(o.background.b * 255 + 0.5f), 2);
    };
    // Half way down the notch, in the middle: background; at the shoulders, petal. The
    // entire petal covers both.
    const double s = 1.0 - 0.5 * notched.depth;
    CHECK(background(cut, camera, s, 0.5));
    CHECK_FALSE(background(cut, camera, s, 0.2));
    CHECK_FALSE(background(cut, camera, s, 0.8));
    CHECK_FALSE(background(cut, camera, 0.6, 0.5));  // below the notch the blade is whole
    CHECK_FALSE(background(whole, whole_camera, s, 0.5));
    CHECK_FALSE(background(whole, whole_camera, s, 0.2));
}

TEST_CASE("render: natural look: the anemone's stamens ring its pistil with golden anthers") {
    anthesis::Parameters params =
        anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/anemone.json");
    REQUIRE(params.stamens.enabled);
    anthesis::Simulation sim(params);
    const anthesis::Flower& open = sim.frame(params.animation.frames - 1);
    anthesis::render::OffscreenContext context;
    anthesis::render::Renderer& renderer = context.renderer();
    renderer.set_flower(open, anthesis::tessellate(open, 16));
    anthesis::render::RenderOptions options = anthesis::render::options_from(params);
    options.natural.shadow_size = 0;
    anthesis::render::Camera camera = anthesis::render::default_camera(open);
    camera.pitch_deg = 80.0f;
    const int w = 320, h = 320;
    // Golden pixels (red and green well over blue) within the stamens' reach of the axis.
    auto golden = [&](const anthesis::render::Organs& organs) {
        renderer.set_organs(organs);
        const anthesis::io::Image image = context.render(camera, options, w, h);
        const glm::vec2 centre = to_pixel(camera, anthesis::Vec3(0, 0, 0.3), w, h);
        const float reach = glm::length(
            to_pixel(camera, anthesis::Vec3(anthesis::petal_ring(open), 0, 0.3), w, h) - centre);
        int n = 0;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const std::uint8_t* px = image.pixel(x, y);
                if (glm::length(glm::vec2(x, y) - centre) < 1.6f * reach && px[0] > 160 &&
                    px[1] > 110 && px[2] + 90 < px[1] && px[0] > px[1]) {
                    ++n;
                }
            }
        }
        return n;
    };
    anthesis::render::Organs organs = anthesis::render::organs_of(open, params);
    REQUIRE_FALSE(organs.anthers.triangles.empty());
    REQUIRE_FALSE(organs.pistil.triangles.empty());
    const int with = golden(organs);
    organs.filaments = {};
    organs.anthers = {};
    organs.pistil = {};
    const int without = golden(organs);
    INFO(with << " golden pixels with the stamens, " << without << " without");
    CHECK(with > 150);
    CHECK(without * 4 < with);
}

TEST_CASE("render: natural look: the veins show as contrast across the petals") {
    const anthesis::Parameters params = anthesis::io::load_preset("");
    anthesis::Simulation sim(params);
    const anthesis::Flower& open = sim.frame(239);
    anthesis::render::OffscreenContext context;
    anthesis::render::Renderer& renderer = context.renderer();
    renderer.set_flower(open, anthesis::tessellate(open, 32));
    anthesis::render::RenderOptions options = anthesis::render::options_from(params);
    options.natural.shadow_size = 0;
    anthesis::render::Camera camera = anthesis::render::default_camera(open);
    camera.pitch_deg = 80.0f;
    camera.distance *= 0.6f;  // close enough that the petals' veins are a few pixels apart
    const int w = 400, h = 300;
    // How much the luminance changes from pixel to pixel along rows, within the petals
    // (pink: red well over green; the ground is green): across a petal, a vein is a dip.
    auto roughness = [&]() {
        const anthesis::io::Image image = context.render(camera, options, w, h);
        auto petal = [&](int x, int y) {
            const std::uint8_t* px = image.pixel(x, y);
            return px[0] > px[1] + 30;
        };
        double sum = 0.0;
        for (int y = 0; y < h; ++y) {
            for (int x = 1; x < w; ++x) {
                if (petal(x, y) && petal(x - 1, y)) {
                    sum +=
                        std::abs(luminance(image.pixel(x, y)) - luminance(image.pixel(x - 1, y)));
                }
            }
        }
        return sum;
    };
    const double plain = roughness();  // no vein map yet: no veins
    anthesis::render::VeinUpload().update(renderer, params);
    const double veined = roughness();
    options.natural.veins = 0.0f;
    const double off = roughness();
    INFO("row-to-row luminance change: no map " << plain << ", veins " << veined << ", contrast 0 "
                                                << off);
    CHECK(off == Approx(plain).epsilon(1e-6));
    CHECK(veined > 1.15 * plain);
}

// Antialiasing (ImageTarget's samples a pixel): where the petals' outline crosses a pixel
// on the plain look's flat background, the pixel is a blend of the petal (its inner
// neighbour, across the outline from the background) and the background. Single-sampled,
// each pixel is one or the other; 4× multisampled, most outline pixels are blends, in
// quarters; 16 samples (4× multisampled at twice the size, averaged down) blend in finer
// steps.
TEST_CASE("render: antialiasing blends the petals' outline into the background") {
    Scene scene;
    const anthesis::render::RenderOptions options = plain();
    const std::array<int, 3> bg{static_cast<int>(options.background.r * 255 + 0.5f),
                                static_cast<int>(options.background.g * 255 + 0.5f),
                                static_cast<int>(options.background.b * 255 + 0.5f)};
    struct Outline {
        int pixels = 0;            // petal pixels with the background beside them
        int blended = 0;           // of those, a blend: a tenth to nine tenths of the way
        double off_quarter = 0.0;  // the blends' mean distance from a multiple of 1/4
    };
    auto outline = [&](int samples) {
        const int w = 320, h = 240;
        const anthesis::io::Image image =
            scene.context.render(scene.camera, options, w, h, samples);
        auto is_bg = [&](int x, int y) { return near(image.pixel(x, y), bg[0], bg[1], bg[2], 2); };
        Outline o;
        for (int y = 2; y < h - 2; ++y) {
            for (int x = 2; x < w - 2; ++x) {
                if (is_bg(x, y)) {
                    continue;
                }
                for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
                    if (!is_bg(x + dx, y + dy) || is_bg(x - dx, y - dy)) {
                        continue;
                    }
                    // How far the pixel is from the background towards its inner neighbour.
                    const std::uint8_t* p = image.pixel(x, y);
                    const std::uint8_t* q = image.pixel(x - dx, y - dy);
                    double along = 0.0, span = 0.0;
                    for (int c = 0; c < 3; ++c) {
                        along += (p[c] - bg[c]) * (q[c] - bg[c]);
                        span += (q[c] - bg[c]) * (q[c] - bg[c]);
                    }
                    const double t = std::clamp(along / std::max(span, 1.0), 0.0, 1.0);
                    ++o.pixels;
                    if (t > 0.1 && t < 0.9) {
                        ++o.blended;
                        o.off_quarter += std::abs(t - std::round(4.0 * t) / 4.0);
                    }
                    break;
                }
            }
        }
        o.off_quarter /= std::max(o.blended, 1);
        return o;
    };
    const Outline none = outline(1), four = outline(4), sixteen = outline(16);
    INFO("outline pixels " << none.pixels << " / " << four.pixels << " / " << sixteen.pixels
                           << ", blended " << none.blended << " / " << four.blended << " / "
                           << sixteen.blended << ", off a quarter " << none.off_quarter << " / "
                           << four.off_quarter << " / " << sixteen.off_quarter);
    REQUIRE(none.pixels > 200);
    REQUIRE(four.pixels > 200);
    REQUIRE(sixteen.pixels > 200);
    // Share of the outline blended: without antialiasing only where the petal's own shade
    // changes at its edge (some 23 %), with it most (some 80 %).
    auto share = [](const Outline& o) { return static_cast<double>(o.blended) / o.pixels; };
    CHECK(share(none) < 0.35);
    CHECK(share(four) > 0.6);
    CHECK(share(sixteen) > 0.6);
    CHECK(share(four) > 2.0 * share(none));
    // 4 samples blend in quarters (0.043 from the nearest quarter on average); 16 in
    // sixteenths, spread between them (0.063, as far as values spread at random are).
    CHECK(sixteen.off_quarter > four.off_quarter + 0.01);
    // The default is 4× multisampling: the same picture as asking for 4.
    CHECK(scene.render(options, 320, 240).rgba ==
          scene.context.render(scene.camera, options, 320, 240, 4).rgba);
    CHECK_THROWS_WITH(scene.context.render(scene.camera, options, 320, 240, 2),
                      Catch::Contains("antialiasing 2: expected 1 (none), 4"));
}

TEST_CASE("render: natural look: the daisy's bracts show green under the head") {
    // The open daisy seen from a little below, with its involucral bracts and without:
    // the bracts add green pixels (the stem and the receptacle are green in both), and
    // those lie under the head's centre in the picture.
    auto green_pixels = [](bool bracts, int& below) {
        const anthesis::Parameters params = anthesis::io::load_preset(
            std::string(ANTHESIS_PRESET_DIR) + "/daisy-13.json",
            {std::string("sepals.enabled=") + (bracts ? "true" : "false")});
        anthesis::Simulation sim(params);
        const anthesis::Flower& open = sim.frame(params.animation.frames - 1);
        anthesis::render::OffscreenContext context;
        anthesis::render::Renderer& renderer = context.renderer();
        renderer.set_flower(open, anthesis::tessellate(open, 16));
        renderer.set_organs(anthesis::render::organs_of(open, params));
        anthesis::render::RenderOptions options = anthesis::render::options_from(params);
        blue_setting(options);
        anthesis::render::Camera camera = anthesis::render::default_camera(open);
        camera.target = glm::vec3(0.0f, 0.0f, 0.0f);
        camera.pitch_deg = -12.0f;
        const int w = 360, h = 270;
        const anthesis::io::Image image = context.render(camera, options, w, h);
        const glm::vec2 centre = to_pixel(camera, anthesis::Vec3(0, 0, 0), w, h);
        int green = 0;
        below = 0;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const std::uint8_t* px = image.pixel(x, y);
                if (px[1] > px[0] + 12 && px[1] > px[2] + 12) {
                    ++green;
                    below += static_cast<float>(y) > centre.y ? 1 : 0;
                }
            }
        }
        return green;
    };
    int below_with = 0, below_without = 0;
    const int with = green_pixels(true, below_with), without = green_pixels(false, below_without);
    INFO("green pixels: " << with << " with bracts (" << below_with << " below the centre), "
                          << without << " without (" << below_without << ")");
    CHECK(with > 2 * without + 300);
    CHECK(below_with > below_without + 300);
}

TEST_CASE("render: natural look: the lily's tepals carry spots and a green midrib band") {
    // The open lily seen from above, on a blue sky and ground: its spots are dark crimson
    // pixels on the tepals that are there only with the spot map; the midrib band adds
    // yellow-green ones near the centre; and with petaloid sepals off the outer three
    // tepals turn bract green.
    anthesis::Parameters params =
        anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/lily.json");
    REQUIRE(params.sepals.enabled);
    REQUIRE(params.look.petaloid_sepals);
    REQUIRE(params.look.petal.spots.count > 0);
    REQUIRE(params.look.petal.midrib.width > 0.0);
    anthesis::Simulation sim(params);
    const anthesis::Flower& open = sim.frame(params.animation.frames - 1);
    anthesis::render::OffscreenContext context;
    anthesis::render::Renderer& renderer = context.renderer();
    renderer.set_flower(open, anthesis::tessellate(open, 24));
    anthesis::render::Camera camera = anthesis::render::default_camera(open);
    camera.pitch_deg = 85.0f;
    camera.distance *= 0.5f;  // the tepals fill the picture: their spots a few pixels wide
    const int w = 400, h = 400;
    struct Pixels {
        int spot = 0, band = 0, green = 0;
    };
    auto count = [&](const anthesis::Parameters& p) {
        anthesis::render::VeinUpload().update(renderer, p);
        anthesis::render::RenderOptions options = anthesis::render::options_from(p);
        blue_setting(options);
        const anthesis::io::Image image = context.render(camera, options, w, h);
        Pixels n;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const std::uint8_t* px = image.pixel(x, y);
                const int r = px[0], g = px[1], b = px[2];
                n.spot += r > 2 * g + 25 && r < 150 && b < r ? 1 : 0;    // dark crimson
                n.band += r > 140 && g > 140 && g > b + 60 ? 1 : 0;      // yellow-green
                n.green += g > r + 12 && g > b + 12 && r < 120 ? 1 : 0;  // bract green
            }
        }
        return n;
    };
    const Pixels lily = count(params);
    anthesis::Parameters no_spots = params;
    no_spots.look.petal.spots.count = 0;
    const Pixels plain_tepals = count(no_spots);
    anthesis::Parameters no_band = params;
    no_band.look.petal.midrib.width = 0.0;
    const Pixels unbanded = count(no_band);
    anthesis::Parameters green = params;
    green.look.petaloid_sepals = false;
    const Pixels bracts = count(green);
    INFO("spot pixels " << lily.spot << " with spots, " << plain_tepals.spot << " without; band "
                        << lily.band << " with, " << unbanded.band << " without; green "
                        << lily.green << " as tepals, " << bracts.green << " as sepals");
    CHECK(lily.spot > 400);
    CHECK(lily.spot > 3 * plain_tepals.spot);
    CHECK(lily.band > 150);
    CHECK(lily.band > 2 * unbanded.band);
    CHECK(bracts.green > 3000);
    CHECK(bracts.green > 5 * (lily.green + 50));
}

// The lily's bud is green (look.petal.bud) and its tepals colour as they open: at frame 0
// its pixels are greener than without the bud's green; open, the picture is the same.
TEST_CASE("render: natural look: the lily's bud is green, and the open flower is not") {
    anthesis::Parameters params =
        anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/lily.json");
    REQUIRE(params.look.petal.bud.amount > 0.5);
    anthesis::Simulation sim(params);
    const anthesis::Flower& bud = sim.frame(0);
    const anthesis::Flower& open = sim.frame(params.animation.frames - 1);
    for (const auto& petal : bud.petals) {
        CHECK(anthesis::petal_bud_fade(petal) == Approx(1.0));
    }
    for (const auto& petal : open.petals) {
        CHECK(anthesis::petal_bud_fade(petal) == Approx(0.0).margin(1e-12));
    }
    anthesis::render::OffscreenContext context;
    anthesis::render::Renderer& renderer = context.renderer();
    anthesis::Parameters pink = params;
    pink.look.petal.bud.amount = 0.0;
    struct Shown {
        double green = 0.0;  // the mean of g − r over the flower's pixels
        int pixels = 0;
        anthesis::io::Image image;
    };
    auto shown = [&](const anthesis::Flower& f, const anthesis::Parameters& p) {
        renderer.set_flower(f, anthesis::tessellate(f, 16));
        anthesis::render::VeinUpload().update(renderer, p);
        anthesis::render::RenderOptions options = anthesis::render::options_from(p);
        blue_setting(options);
        anthesis::render::Camera camera;
        camera.frame(f.bounds());
        Shown out;
        out.image = context.render(camera, options, 200, 200);
        for (int y = 0; y < 200; ++y) {
            for (int x = 0; x < 200; ++x) {
                const std::uint8_t* px = out.image.pixel(x, y);
                if (!(px[2] > px[0] + 40 && px[2] > px[1] + 40)) {  // not the blue setting
                    out.green += px[1] - px[0];
                    ++out.pixels;
                }
            }
        }
        out.green /= std::max(out.pixels, 1);
        return out;
    };
    const Shown green_bud = shown(bud, params), pink_bud = shown(bud, pink);
    INFO("bud: g - r " << green_bud.green << " over " << green_bud.pixels << " pixels, "
                       << pink_bud.green << " without the bud's green");
    REQUIRE(green_bud.pixels > 500);
    CHECK(green_bud.green > pink_bud.green + 40.0);
    CHECK(pink_bud.green < -40.0);  // crimson-pink without it
    const Shown a = shown(open, params), b = shown(open, pink);
    CHECK(a.image.rgba == b.image.rgba);
}

TEST_CASE(
    "render: a scene's flowers each get their florets, stem and receptacle where they stand") {
    // bed-3x3's nine flowers: the organs of each, from its own parameters, moved to its
    // place; so its receptacle's centre lies over its offset and its florets round it.
    anthesis::SceneParams bed = anthesis::io::load_scene(
        std::string(ANTHESIS_SCENE_DIR) + "/bed-3x3.json", {"animation.frames=40"});
    bed.collision = false;
    REQUIRE(bed.flowers.size() == 9);
    anthesis::SceneSimulation sim(bed);
    const anthesis::SceneFrame& frame = sim.frame(30);
    REQUIRE(frame.frame == 30);
    const anthesis::render::Organs all = anthesis::render::scene_organs(sim.parameters(), frame);
    std::size_t stem = 0, receptacle = 0, florets = 0;
    for (std::size_t i = 0; i < frame.flowers.size(); ++i) {
        const anthesis::SceneFlower& f = sim.parameters().flowers[i];
        const anthesis::render::Organs one =
            anthesis::render::organs_of(frame.flowers[i], f.params);
        REQUIRE_FALSE(one.receptacle.vertices.empty());
        REQUIRE_FALSE(one.florets.empty());
        // This flower's receptacle, where the merged mesh holds it: centred over its offset.
        anthesis::Vec3 centre = anthesis::Vec3::Zero();
        for (std::size_t k = 0; k < one.receptacle.vertices.size(); ++k) {
            centre += all.receptacle.vertices[receptacle + k];
        }
        centre /= static_cast<double>(one.receptacle.vertices.size());
        INFO("flower " << i << " at " << f.placement.offset.transpose() << ", its receptacle at "
                       << centre.transpose());
        CHECK(std::hypot(centre.x() - f.placement.offset.x(), centre.y() - f.placement.offset.y()) <
              1e-6);
        // Its florets within its head's reach of it, facing up.
        for (std::size_t k = 0; k < one.florets.size(); ++k) {
            const anthesis::Floret& fl = all.florets[florets + k];
            CHECK(std::hypot(fl.position.x() - f.placement.offset.x(),
                             fl.position.y() - f.placement.offset.y()) < 3.0 * f.placement.scale);
            CHECK(fl.axis.z() > 0.5);
            CHECK(fl.radius == Approx(one.florets[k].radius * f.placement.scale));
        }
        stem += one.stem.vertices.size();
        receptacle += one.receptacle.vertices.size();
        florets += one.florets.size();
    }
    CHECK(all.stem.vertices.size() == stem);
    CHECK(all.receptacle.vertices.size() == receptacle);
    CHECK(all.florets.size() == florets);
    for (const auto& t : all.stem.triangles) {
        for (std::uint32_t v : t) {
            CHECK(v < all.stem.vertices.size());
        }
    }
}
