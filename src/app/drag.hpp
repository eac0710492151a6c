// Dragging a control point with the mouse (the user's intervention, MODEL.md §10):
// picking the marker under the cursor, and where the cursor's ray meets the plane through
// the grabbed point facing the camera. Window pixels, y down, as GLFW reports the cursor.
#pragma once

#include "anthesis/flower.hpp"
#include "anthesis/petal_physics.hpp"
#include "render/camera.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

namespace anthesis::app {

inline glm::vec3 to_glm(const Vec3& v) {
    return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

// The view as the window shows it: camera, and the window's size in the cursor's units.
struct View {
    render::Camera camera;
    float width = 1.0f, height = 1.0f;

    glm::mat4 view_projection() const {
        return camera.projection(width / std::max(height, 1.0f)) * camera.view();
    }

    // Where a world point appears, in pixels; nullopt when it is behind the eye.
    std::optional<glm::vec2> project(const glm::vec3& p) const {
        const glm::vec4 c = view_projection() * glm::vec4(p, 1.0f);
        if (c.w <= 1e-6f) {
            return std::nullopt;
        }
        return glm::vec2((c.x / c.w + 1.0f) * 0.5f * width, (1.0f - c.y / c.w) * 0.5f * height);
    }

    // The ray through pixel (x, y): its points on the near and the far plane.
    std::pair<glm::vec3, glm::vec3> ray(float x, float y) const {
        const glm::mat4 inverse = glm::inverse(view_projection());
        const float nx = 2.0f * x / width - 1.0f, ny = 1.0f - 2.0f * y / height;
        glm::vec4 a = inverse * glm::vec4(nx, ny, -1.0f, 1.0f);
        glm::vec4 b = inverse * glm::vec4(nx, ny, 1.0f, 1.0f);
        return {glm::vec3(a) / a.w, glm::vec3(b) / b.w};
    }

    // Where the ray through pixel (x, y) meets the horizontal plane at height z; nullopt
    // when it runs (nearly) parallel to it or meets it behind the eye.
    std::optional<glm::vec3> on_horizontal(float x, float y, float z) const {
        const auto [near_point, far_point] = ray(x, y);
        const glm::vec3 dir = far_point - near_point;
        if (std::abs(dir.z) < 1e-3f * glm::length(dir)) {
            return std::nullopt;
        }
        const float t = (z - near_point.z) / dir.z;
        if (t < 0.0f) {
            return std::nullopt;
        }
        return near_point + t * dir;
    }

    // Where the ray through pixel (x, y) meets the plane through `on` facing the camera.
    glm::vec3 on_plane(float x, float y, const glm::vec3& on) const {
        const auto [near_point, far_point] = ray(x, y);
        const glm::vec3 dir = far_point - near_point;
        const glm::vec3 normal = glm::normalize(camera.target - camera.eye());
        const float d = glm::dot(dir, normal);
        if (std::abs(d) < 1e-9f) {
            return on;
        }
        return near_point + dir * (glm::dot(on - near_point, normal) / d);
    }
};

struct PointPick {
    int petal = 0;
    int point = 0;          // i × 4 + j
    float distance = 0.0f;  // pixels from the cursor
};

// The control point whose marker is nearest the cursor within `radius` pixels, leaving out
// the points the receptacle holds (they do not move).
inline std::optional<PointPick> pick_point(const Flower& flower, PetalShape shape, const View& view,
                                           float x, float y, float radius = 10.0f) {
    const PetalSupport support = petal_support(shape);
    std::optional<PointPick> best;
    for (std::size_t p = 0; p < flower.petals.size(); ++p) {
        for (std::size_t k = 0; k < 16; ++k) {
            if (support.pinned[k]) {
                continue;
            }
            const auto at = view.project(to_glm(flower.petals[p].patch.p[k]));
            if (!at) {
                continue;
            }
            const float d = glm::length(*at - glm::vec2(x, y));
            if (d <= radius && (!best || d < best->distance)) {
                best = PointPick{static_cast<int>(p), static_cast<int>(k), d};
            }
        }
    }
    return best;
}

// A point being dragged: which, and the plane it moves in.
struct Drag {
    int petal = 0;
    int point = 0;
    glm::vec3 origin{0.0f};       // where it was when grabbed
    glm::vec3 target{0.0f};       // where the cursor pulls it
    glm::vec3 grab_offset{0.0f};  // from the cursor's point on the plane to the grabbed one
};

}  // namespace anthesis::app
