#include "render/camera.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace anthesis::render {

glm::vec3 Camera::eye() const {
    const float yaw = glm::radians(yaw_deg), pitch = glm::radians(pitch_deg);
    const glm::vec3 dir(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                        std::sin(pitch));
    return target + distance * dir;
}

glm::mat4 Camera::view() const {
    return glm::lookAt(eye(), target, glm::vec3(0, 0, 1));
}

glm::mat4 Camera::projection(float aspect) const {
    const float near_plane = std::max(1e-3f, distance * 0.01f);
    const float far_plane = distance * 100.0f;
    const glm::mat4 shift = glm::translate(glm::mat4(1.0f), glm::vec3(lens_shift_x, 0.0f, 0.0f));
    return shift * glm::perspective(glm::radians(fov_deg), aspect, near_plane, far_plane);
}

void Camera::frame(const Box3& box) {
    if (box.isEmpty()) {
        return;
    }
    const Vec3 c = box.center();
    target =
        glm::vec3(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z()));
    const float radius = std::max(1e-3f, static_cast<float>(box.diagonal().norm() * 0.5));
    distance = 0.85f * radius / std::sin(glm::radians(fov_deg) * 0.5f);
}

void Camera::orbit(float dx_pixels, float dy_pixels) {
    yaw_deg -= dx_pixels * 0.4f;
    pitch_deg = std::clamp(pitch_deg + dy_pixels * 0.4f, -89.0f, 89.0f);
}

void Camera::pan(float dx_pixels, float dy_pixels, float viewport_height) {
    const glm::mat4 v = view();
    const glm::vec3 right(v[0][0], v[1][0], v[2][0]);
    const glm::vec3 up(v[0][1], v[1][1], v[2][1]);
    const float world_per_pixel =
        2.0f * distance * std::tan(glm::radians(fov_deg) * 0.5f) / std::max(1.0f, viewport_height);
    target += (-dx_pixels * right + dy_pixels * up) * world_per_pixel;
}

void Camera::zoom(float wheel_steps) {
    distance = std::clamp(distance * std::pow(0.88f, wheel_steps), 0.05f, 1e4f);
}

}  // namespace anthesis::render
