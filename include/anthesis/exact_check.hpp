// The exact checker: every triangle pair of two dense tessellations, pruned by a bounding
// volume tree — the ground truth for tests and for the on-screen count.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/triangle_mesh.hpp"
#include "anthesis/triangle_predicates.hpp"

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace anthesis {

// An axis-aligned box tree over a mesh's triangles (median split on the longest axis).
class TriangleTree {
  public:
    explicit TriangleTree(TriangleMesh mesh) : mesh_(std::move(mesh)) {
        const int n = static_cast<int>(mesh_.triangles.size());
        order_.reserve(static_cast<std::size_t>(n));
        for (int k = 0; k < n; ++k) {
            order_.push_back(k);
        }
        if (!order_.empty()) {
            build(0, static_cast<int>(order_.size()));
        }
    }

    const TriangleMesh& mesh() const { return mesh_; }
    bool empty() const { return nodes_.empty(); }

    // Whether any triangle of this mesh intersects any of the other's; counts the
    // triangle pairs tested.
    bool intersects(const TriangleTree& other, long* pair_tests = nullptr) const {
        if (empty() || other.empty()) {
            return false;
        }
        return descend(0, other, 0, pair_tests);
    }

  private:
    struct Node {
        Box3 box;
        int first = 0, count = 0;  // leaf: triangles order_[first, first + count)
        int left = -1, right = -1;
    };

    Box3 triangle_box(int t) const {
        Box3 b;
        for (int v : mesh_.triangles[static_cast<std::size_t>(t)]) {
            b.extend(mesh_.vertices[static_cast<std::size_t>(v)]);
        }
        return b;
    }

    int build(int first, int count) {
        const int index = static_cast<int>(nodes_.size());
        nodes_.push_back({});
        Box3 box;
        for (int k = first; k < first + count; ++k) {
            box.extend(triangle_box(order_[static_cast<std::size_t>(k)]));
        }
        nodes_[static_cast<std::size_t>(index)].box = box;
        if (count <= 4) {
            nodes_[static_cast<std::size_t>(index)].first = first;
            nodes_[static_cast<std::size_t>(index)].count = count;
            return index;
        }
        int axis = 0;
        box.diagonal().maxCoeff(&axis);
        const auto mid = order_.begin() + first + count / 2;
        std::nth_element(order_.begin() + first, mid, order_.begin() + first + count,
                         [&](int a, int b) {
                             return triangle_box(a).center()[axis] < triangle_box(b).center()[axis];
                         });
        const int left = build(first, count / 2);
        const int right = build(first + count / 2, count - count / 2);
        nodes_[static_cast<std::size_t>(index)].left = left;
        nodes_[static_cast<std::size_t>(index)].right = right;
        return index;
    }

    bool descend(int a, const TriangleTree& other, int b, long* pair_tests) const {
        const Node& na = nodes_[static_cast<std::size_t>(a)];
        const Node& nb = other.nodes_[static_cast<std::size_t>(b)];
        if (!na.box.intersects(nb.box)) {
            return false;
        }
        const bool leaf_a = na.left < 0, leaf_b = nb.left < 0;
        if (leaf_a && leaf_b) {
            for (int i = na.first; i < na.first + na.count; ++i) {
                const auto& ta =
                    mesh_.triangles[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])];
                for (int j = nb.first; j < nb.first + nb.count; ++j) {
                    const auto& tb = other.mesh_.triangles[static_cast<std::size_t>(
                        other.order_[static_cast<std::size_t>(j)])];
                    if (pair_tests != nullptr) {
                        ++*pair_tests;
                    }
                    if (triangles_intersect(
                            mesh_.vertices[static_cast<std::size_t>(ta[0])],
                            mesh_.vertices[static_cast<std::size_t>(ta[1])],
                            mesh_.vertices[static_cast<std::size_t>(ta[2])],
                            other.mesh_.vertices[static_cast<std::size_t>(tb[0])],
                            other.mesh_.vertices[static_cast<std::size_t>(tb[1])],
                            other.mesh_.vertices[static_cast<std::size_t>(tb[2])])) {
                        return true;
                    }
                }
            }
            return false;
        }
        // Open the larger box (or the one that is not a leaf).
        const bool open_a = leaf_b || (!leaf_a && na.box.diagonal().squaredNorm() >=
                                                      nb.box.diagonal().squaredNorm());
        if (open_a) {
            return descend(na.left, other, b, pair_tests) ||
                   descend(na.right, other, b, pair_tests);
        }
        return descend(a, other, nb.left, pair_tests) || descend(a, other, nb.right, pair_tests);
    }

    TriangleMesh mesh_;
    std::vector<int> order_;
    std::vector<Node> nodes_;
};

// The exact checker's forward-differencing steps per side of a petal: the surfaces sampled
// as the hierarchy samples them by default (2^3 sub-patches a side at depth 3, 4-step
// leaves), the resolution at which "no collision" is claimed.
inline constexpr int kExactCheckSteps = 32;

// The exact checker: which petal pairs of a flower intersect, at `steps` per side.
inline std::vector<std::pair<int, int>> exact_collisions(const Flower& flower,
                                                         int steps = kExactCheckSteps) {
    std::vector<TriangleTree> trees;
    trees.reserve(flower.petals.size());
    for (const PetalState& p : flower.petals) {
        trees.emplace_back(patch_mesh(p.patch, steps, p.outline));
    }
    std::vector<std::pair<int, int>> pairs;
    for (std::size_t a = 0; a < trees.size(); ++a) {
        for (std::size_t b = a + 1; b < trees.size(); ++b) {
            if (flower.petals[a].patch.bounds().intersects(flower.petals[b].patch.bounds()) &&
                trees[a].intersects(trees[b])) {
                pairs.emplace_back(static_cast<int>(a), static_cast<int>(b));
            }
        }
    }
    return pairs;
}

}  // namespace anthesis
