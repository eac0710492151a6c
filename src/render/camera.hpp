// An orbit camera about a target point, z up: drag to orbit, pan in the view plane, zoom
// by distance. Shared by the app and the headless renderer so both frame a flower alike.
#pragma once

#include "anthesis/bezier_patch.hpp"

#include <glm/glm.hpp>

namespace anthesis::render {

struct Camera {
    glm::vec3 target{0.0f, 0.0f, 0.0f};
    float distance = 10.0f;   // from target to eye, cm
    float yaw_deg = 55.0f;    // about +z, 0 = eye on +x, 90 = eye on +y
    float pitch_deg = 32.0f;  // above the x–y plane
    float fov_deg = 35.0f;    // vertical field of view
    // Horizontal shift of the image centre in normalised device units (−1..1), so the
    // target sits in the middle of the part of the window a side panel leaves free.
    float lens_shift_x = 0.0f;

    glm::vec3 eye() const;
    glm::mat4 view() const;
    glm::mat4 projection(float aspect) const;

    // Places the target at the box centre and backs off until the box's bounding sphere
    // fits the view with a margin.
    void frame(const Box3& box);
    void orbit(float dx_pixels, float dy_pixels);
    // Moves the target in the view plane so the point under the cursor follows it.
    void pan(float dx_pixels, float dy_pixels, float viewport_height);
    void zoom(float wheel_steps);
};

}  // namespace anthesis::render
