// An animated attribute (a part's positions, normals or colours over its frames) as a few
// morph targets: the first frame, plus a small basis of displacement fields whose weights
// change from frame to frame (docs/MODEL.md §21.2). A petal's surface is a linear
// combination of its 16 control points, so however it grows, droops or falls its positions
// span at most 48 such fields; the basis finds them (and fewer where fewer suffice) without
// being told.
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace anthesis::io {

struct MorphBasis {
    std::vector<float> base;                  // the first frame, n values
    std::vector<std::vector<float>> targets;  // K displacement fields, n values each
    std::vector<std::vector<float>> weights;  // per frame, K weights
    double max_error = 0.0;                   // the largest |reconstruction − frame| of any value
};

// The largest |base + Σ w_k target_k − frame| of any value of any frame: what a reader
// reconstructs from the floats written.
inline double reconstruction_error(const std::vector<std::vector<float>>& frames,
                                   const MorphBasis& basis) {
    double err = 0.0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        for (std::size_t i = 0; i < basis.base.size(); ++i) {
            double value = basis.base[i];
            for (std::size_t k = 0; k < basis.targets.size(); ++k) {
                value += static_cast<double>(basis.weights[f][k]) * basis.targets[k][i];
            }
            err = std::max(err, std::abs(value - static_cast<double>(frames[f][i])));
        }
    }
    return err;
}

// The same reconstruction with every weight in 0..1 (Blender keeps a shape key's value
// within its slider's range, 0..1 unless its importer widens it): target k scaled by its
// weights' range, and the base moved by the least of them (so the first frame's weights are
// no longer 0). max_error is measured again.
inline void unit_weights(MorphBasis& basis, const std::vector<std::vector<float>>& frames) {
    for (std::size_t k = 0; k < basis.targets.size(); ++k) {
        double lo = basis.weights.front()[k], hi = lo;
        for (const std::vector<float>& w : basis.weights) {
            lo = std::min(lo, static_cast<double>(w[k]));
            hi = std::max(hi, static_cast<double>(w[k]));
        }
        const double range = std::max(hi - lo, 1e-30);
        std::vector<float>& target = basis.targets[k];
        for (std::size_t i = 0; i < target.size(); ++i) {
            basis.base[i] = static_cast<float>(basis.base[i] + lo * target[i]);
            target[i] = static_cast<float>(target[i] * range);
        }
        for (std::vector<float>& w : basis.weights) {
            w[k] = static_cast<float>((w[k] - lo) / range);
        }
    }
    basis.max_error = reconstruction_error(frames, basis);
}

// `frames`: F ≥ 1 frames of n values each. Keeps the fewest principal directions of the
// frames' displacements from the first whose reconstruction base + Σ w_k target_k is
// within `tolerance` of every value of every frame (checked, not estimated), at most
// `max_targets` of them (then max_error says how far it is). The weights of the first
// frame are all 0.
inline MorphBasis morph_basis(const std::vector<std::vector<float>>& frames, double tolerance,
                              std::size_t max_targets) {
    if (frames.empty()) {
        throw std::invalid_argument("morph_basis: no frames");
    }
    const std::size_t n = frames.front().size();
    const auto count = static_cast<Eigen::Index>(frames.size());
    for (const std::vector<float>& f : frames) {
        if (f.size() != n) {
            throw std::invalid_argument("morph_basis: frames of different sizes");
        }
    }
    MorphBasis out;
    out.base = frames.front();
    out.weights.assign(frames.size(), {});
    // The displacements D (n × F) and their Gram matrix DᵀD, whose eigenvectors are the
    // right singular vectors of D: F × F however large the mesh.
    Eigen::MatrixXd d(static_cast<Eigen::Index>(n), count);
    for (Eigen::Index f = 0; f < count; ++f) {
        const std::vector<float>& frame = frames[static_cast<std::size_t>(f)];
        for (std::size_t i = 0; i < n; ++i) {
            d(static_cast<Eigen::Index>(i), f) =
                static_cast<double>(frame[i]) - static_cast<double>(out.base[i]);
        }
    }
    Eigen::MatrixXd residual = d;
    auto worst = [&residual] {
        return residual.size() == 0 ? 0.0 : residual.cwiseAbs().maxCoeff();
    };
    out.max_error = worst();
    if (out.max_error <= tolerance || count < 2) {
        return out;
    }
    const Eigen::MatrixXd gram = d.transpose() * d;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram);
    const Eigen::VectorXd& values = eigen.eigenvalues();  // ascending
    for (Eigen::Index k = count - 1; k >= 0 && out.targets.size() < max_targets; --k) {
        const double lambda = values(k);
        if (!(lambda > 0.0)) {
            break;
        }
        // The field u = D v / σ and the weights σ v: the k-th term of D's SVD.
        const Eigen::VectorXd v = eigen.eigenvectors().col(k);
        const double sigma = std::sqrt(lambda);
        const Eigen::VectorXd u = d * v / sigma;
        const Eigen::VectorXd w = v * sigma;
        residual.noalias() -= u * w.transpose();
        std::vector<float> target(n);
        for (std::size_t i = 0; i < n; ++i) {
            target[i] = static_cast<float>(u(static_cast<Eigen::Index>(i)));
        }
        out.targets.push_back(std::move(target));
        // The first frame's displacement is zero, so its weight is too (σ v₀ is rounding).
        for (Eigen::Index f = 0; f < count; ++f) {
            out.weights[static_cast<std::size_t>(f)].push_back(f == 0 ? 0.0f
                                                                      : static_cast<float>(w(f)));
        }
        out.max_error = worst();
        if (out.max_error <= tolerance) {
            break;
        }
    }
    out.max_error = reconstruction_error(frames, out);
    return out;
}

}  // namespace anthesis::io
