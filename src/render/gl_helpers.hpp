// What renderer.cpp and natural_look.cpp share: uniforms by name, the petal shader's
// vertex layout, and solid meshes appended in it. Internal to the renderer.
#pragma once

#include "anthesis/forward_difference.hpp"
#include "anthesis/solid_mesh.hpp"
#include "render/gl.hpp"

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cstdint>
#include <vector>

namespace anthesis::render::detail {

inline GLint uniform(GLuint program, const char* name) {
    return glGetUniformLocation(program, name);
}

inline void set_vec3(GLuint program, const char* name, const glm::vec3& v) {
    glUniform3fv(uniform(program, name), 1, glm::value_ptr(v));
}

inline void append_point(std::vector<float>& out, const Vec3& p) {
    out.push_back(static_cast<float>(p.x()));
    out.push_back(static_cast<float>(p.y()));
    out.push_back(static_cast<float>(p.z()));
}

// One vertex in the petal shader's layout: position, normal, and (s, t), unused here.
inline void append_vertex(std::vector<float>& out, const Vec3& p, const Vec3& n) {
    append_point(out, p);
    append_point(out, n);
    out.push_back(0.0f);
    out.push_back(0.0f);
}

// A solid mesh (an obstacle, the stem, the receptacle) appended in the petal layout.
inline void append_solid(const SolidMesh& mesh, std::vector<float>& vertices,
                         std::vector<std::uint32_t>& indices) {
    const auto first = static_cast<std::uint32_t>(vertices.size() / kFloatsPerVertex);
    for (std::size_t k = 0; k < mesh.vertices.size(); ++k) {
        append_vertex(vertices, mesh.vertices[k], mesh.normals[k]);
    }
    for (const auto& t : mesh.triangles) {
        for (std::uint32_t i : t) {
            indices.push_back(first + i);
        }
    }
}

// The petal shader's vertex layout in the bound VAO and buffer: position, normal and the
// (s, t) parameters, kFloatsPerVertex floats a vertex.
inline void petal_vertex_layout() {
    const GLsizei stride = kFloatsPerVertex * sizeof(float);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(6 * sizeof(float)));
}

}  // namespace anthesis::render::detail
