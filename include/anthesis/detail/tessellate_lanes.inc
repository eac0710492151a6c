// The float VBO walk of forward_difference.hpp on several rows at once, one row per lane:
// one template on the lanes' traits L (detail/simd_lanes.hpp), for AVX2 and AVX-512 alike.
//
// A function's instruction set (its target attribute) cannot depend on a template
// argument, and a function not compiled for an instruction set cannot inline that set's
// operations; so this template is compiled once per instruction set:
// detail/tessellate_simd.hpp includes this file inside a namespace of its own for each,
// with ANTHESIS_FD_TARGET set to that set's target attribute. Hence no #pragma once, and
// nothing included here: it uses what tessellate_simd.hpp has included before it.

#ifndef ANTHESIS_FD_TARGET
#error "detail/tessellate_lanes.inc is included by detail/tessellate_simd.hpp only"
#endif

// L::kWidth lanes of CubicDifferences: lane l is the cubic of row l of a group of rows.
template <class L>
struct CubicLanes {
    typename L::Doubles f, d1, d2, d3;
};

// CubicDifferences::start, lane by lane: cubic a0·u³ + a1·u² + a2·u + a3 (one per lane)
// from u0 on at step h.
template <class L>
ANTHESIS_FD_TARGET __attribute__((always_inline)) inline void start_lanes(
    CubicLanes<L>& d, typename L::Doubles a0, typename L::Doubles a1, typename L::Doubles a2,
    typename L::Doubles a3, double u0, double h) {
    using D = typename L::Doubles;
    const D u = L::doubles(u0);
    const D three_a0_u0 = L::mul(L::mul(L::doubles(3.0), a0), u);
    const D b1 = L::add(a1, three_a0_u0);
    const D b2 = L::fmadd(L::fmadd(L::doubles(2.0), a1, three_a0_u0), u, a2);
    const D b3 = L::fmadd(L::fmadd(L::fmadd(a0, u, a1), u, a2), u, a3);
    const double dd = h * h, ddd = dd * h;
    const D a0_ddd = L::mul(a0, L::doubles(ddd));
    d.f = b3;
    d.d1 = L::fmadd(b1, L::doubles(dd), L::fmadd(b2, L::doubles(h), a0_ddd));
    d.d3 = L::mul(L::doubles(6.0), a0_ddd);
    d.d2 = L::fmadd(b1, L::doubles(2.0 * dd), d.d3);
}

// Steps three cubics' tables n times, storing every value: dst[3m + k] is cubic k at the
// block's sample m (one lane per row). The tables live in locals, hence registers.
template <class L>
ANTHESIS_FD_TARGET __attribute__((always_inline)) inline void walk_cubics(
    const CubicLanes<L> (&d)[3], int n, typename L::Doubles* dst) {
    using D = typename L::Doubles;
    D f0 = d[0].f, f1 = d[1].f, f2 = d[2].f;
    D e0 = d[0].d1, e1 = d[1].d1, e2 = d[2].d1;
    D g0 = d[0].d2, g1 = d[1].d2, g2 = d[2].d2;
    const D h0 = d[0].d3, h1 = d[1].d3, h2 = d[2].d3;
    for (int m = 0; m < n; ++m, dst += 3) {
        dst[0] = f0;
        dst[1] = f1;
        dst[2] = f2;
        f0 = L::add(f0, e0);
        f1 = L::add(f1, e1);
        f2 = L::add(f2, e2);
        e0 = L::add(e0, g0);
        e1 = L::add(e1, g1);
        e2 = L::add(e2, g2);
        g0 = L::add(g0, h0);
        g1 = L::add(g1, h1);
        g2 = L::add(g2, h2);
    }
}

// L::kWidth rows at a time, one per lane, each walked along t at step δ as the scalar walk
// does, its tables restarted every kBlock samples; lanes past the last row repeat the last
// row.
template <class L>
ANTHESIS_FD_TARGET inline void tessellate_lanes(const BezierPatch& patch, int steps_s, int steps_t,
                                                float* out) {
    using D = typename L::Doubles;
    using F = typename L::Floats;
    constexpr int kWidth = L::kWidth;
    checked_vertex_count(steps_s, steps_t, "tessellate");
    const double diameter = patch.diameter();
    if (!(diameter >= kSimdDiameterMin && diameter <= kSimdDiameterMax)) {
        tessellate_scalar(patch, steps_s, steps_t, out);
        return;
    }
    const auto c = patch.power_coefficients();
    const double ds_step = 1.0 / steps_s, dt_step = 1.0 / steps_t;
    const double tiny = patch.degenerate_threshold();
    const D tiny2 = L::doubles(tiny * tiny);
    const std::size_t row_floats = static_cast<std::size_t>(steps_t + 1) * kFloatsPerVertex;
    float t_f[kMaxSteps + 1];  // j·δt, as the scalar walk
    for (int j = 0; j <= steps_t; ++j) {
        t_f[j] = static_cast<float>(j * dt_step);
    }

    CubicLanes<L> pos[3], der_s[3], der_t[3];
    // [k][q][lane]: each lane's ∂P/∂s cubic, for fallbacks.
    alignas(alignof(D)) double row_s[3][4][kWidth];
    // One block's positions and ∂P/∂s, sample by sample, as walk_cubics stores them.
    D p_buf[3 * kBlock], a_buf[3 * kBlock];
    for (int i0 = 0; i0 <= steps_s; i0 += kWidth) {
        int rows[kWidth];
        float* v[kWidth];
        for (int l = 0; l < kWidth; ++l) {
            rows[l] = std::min(i0 + l, steps_s);
            v[l] = out + static_cast<std::size_t>(rows[l]) * row_floats;
        }
        const D s = L::mul(L::of_rows(rows), L::doubles(ds_step));  // i·δs, as the scalar walk
        const F s_f = L::to_floats(s);
        // Each lane's row cubics, by Horner in s (row_cubics, lane by lane).
        D row[3][4], row_sv[3][4];
        for (int k = 0; k < 3; ++k) {
            for (int q = 0; q < 4; ++q) {
                const D c0 = L::doubles(c[k](0, q)), c1 = L::doubles(c[k](1, q));
                const D c2 = L::doubles(c[k](2, q)), c3 = L::doubles(c[k](3, q));
                row[k][q] = L::fmadd(L::fmadd(L::fmadd(c0, s, c1), s, c2), s, c3);
                row_sv[k][q] = L::fmadd(
                    L::fmadd(L::mul(L::doubles(3.0), c0), s, L::mul(L::doubles(2.0), c1)), s, c2);
                L::store(row_s[k][q], row_sv[k][q]);
            }
        }
        for (int j0 = 0; j0 <= steps_t; j0 += kBlock) {
            const int n = std::min(kBlock, steps_t + 1 - j0);
            const double t0 = j0 * dt_step;
            for (int k = 0; k < 3; ++k) {
                start_lanes<L>(pos[k], row[k][0], row[k][1], row[k][2], row[k][3], t0, dt_step);
                start_lanes<L>(der_s[k], row_sv[k][0], row_sv[k][1], row_sv[k][2], row_sv[k][3], t0,
                               dt_step);
                start_lanes<L>(der_t[k], L::zero(), L::mul(L::doubles(3.0), row[k][0]),
                               L::mul(L::doubles(2.0), row[k][1]), row[k][2], t0, dt_step);
            }
            // Three passes, so that each one's tables stay in registers: positions, ∂P/∂s,
            // then ∂P/∂t with the normals and the stores.
            walk_cubics<L>(pos, n, p_buf);
            walk_cubics<L>(der_s, n, a_buf);
            D bx = der_t[0].f, by = der_t[1].f, bz = der_t[2].f;
            D ex = der_t[0].d1, ey = der_t[1].d1, ez = der_t[2].d1;
            const D gx = der_t[0].d2, gy = der_t[1].d2, gz = der_t[2].d2;
            for (int m = 0; m < n; ++m) {
                const int j = j0 + m;
                const D ax = a_buf[3 * m], ay = a_buf[3 * m + 1], az = a_buf[3 * m + 2];
                const D nx = L::fmsub(ay, bz, L::mul(az, by));
                const D ny = L::fmsub(az, bx, L::mul(ax, bz));
                const D nz = L::fmsub(ax, by, L::mul(ay, bx));
                const D len2 = L::fmadd(nx, nx, L::fmadd(ny, ny, L::mul(nz, nz)));
                const unsigned good = L::greater(len2, tiny2);
                const F px = L::to_floats(p_buf[3 * m]);
                const F py = L::to_floats(p_buf[3 * m + 1]);
                const F pz = L::to_floats(p_buf[3 * m + 2]);
                // Normalised in float: the direction is fixed by the double cross product.
                F nxf = L::to_floats(nx), nyf = L::to_floats(ny), nzf = L::to_floats(nz);
                const F len2_f = L::fmadd(nxf, nxf, L::fmadd(nyf, nyf, L::mul(nzf, nzf)));
                const F inv = L::div(L::floats(1.0f), L::sqrt(len2_f));
                nxf = L::mul(nxf, inv);
                nyf = L::mul(nyf, inv);
                nzf = L::mul(nzf, inv);
                const std::size_t at = static_cast<std::size_t>(j) * kFloatsPerVertex;
                // Lanes past the last row store the last row's vertex again: same values.
                L::store_vertices(v, at, px, py, pz, nxf, nyf, nzf, s_f, L::floats(t_f[j]));
                if (good != L::kAllLanes) {
                    alignas(alignof(D)) double a[3][kWidth], b[3][kWidth];
                    L::store(a[0], ax);
                    L::store(a[1], ay);
                    L::store(a[2], az);
                    L::store(b[0], bx);
                    L::store(b[1], by);
                    L::store(b[2], bz);
                    for (int l = 0; l < kWidth; ++l) {
                        if ((good >> l & 1) == 0) {
                            const double al[3] = {a[0][l], a[1][l], a[2][l]};
                            const double bl[3] = {b[0][l], b[1][l], b[2][l]};
                            double rs[3][4];
                            for (int k = 0; k < 3; ++k) {
                                for (int q = 0; q < 4; ++q) {
                                    rs[k][q] = row_s[k][q][l];
                                }
                            }
                            double nl[3];
                            unit_normal(patch, rs, rows[l] * ds_step, j * dt_step, al, bl, tiny,
                                        nl);
                            v[l][at + 3] = static_cast<float>(nl[0]);
                            v[l][at + 4] = static_cast<float>(nl[1]);
                            v[l][at + 5] = static_cast<float>(nl[2]);
                        }
                    }
                }
                bx = L::add(bx, ex);
                by = L::add(by, ey);
                bz = L::add(bz, ez);
                ex = L::add(ex, gx);
                ey = L::add(ey, gy);
                ez = L::add(ez, gz);
            }
        }
    }
}
