#include "anthesis/forward_difference.hpp"
#include "support/assert_near.hpp"
#include "support/opensubdiv_patch.hpp"
#include "support/patches.hpp"

#include <catch2/catch.hpp>

#include <random>

using anthesis::Vec3;

TEST_CASE("opensubdiv: Bfr evaluates the same bicubic surface") {
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 30; ++k) {
        const anthesis::BezierPatch p = k == 0 ? anthesis::testing::lanceolate_base_patch()
                                               : anthesis::testing::random_patch(rng);
        const anthesis::testing::OpenSubdivPatch osd(p);
        for (int n = 0; n < 40; ++n) {
            const double s = n < 4 ? (n / 2) : u(rng), t = n < 4 ? (n % 2) : u(rng);
            Vec3 pos, ds, dt;
            osd.evaluate(s, t, pos, ds, dt);
            anthesis::testing::assert_near(pos, p.evaluate(s, t), 1e-5, "position");
            anthesis::testing::assert_near(ds, p.derivative_s(s, t), 1e-5, "dP/ds");
            anthesis::testing::assert_near(dt, p.derivative_t(s, t), 1e-5, "dP/dt");
        }
    }
}

TEST_CASE("opensubdiv: forward differencing agrees with OpenSubdiv on a 64-step grid") {
    std::mt19937_64 rng(32);
    const anthesis::BezierPatch p = anthesis::testing::random_patch(rng);
    const anthesis::testing::OpenSubdivPatch osd(p);
    const auto samples = anthesis::tessellate_double(p, 64, 64);
    double worst = 0;
    for (int i = 0; i <= 64; ++i) {
        for (int j = 0; j <= 64; ++j) {
            const Vec3 q = osd.evaluate(i / 64.0, j / 64.0);
            worst = std::max(worst,
                             (q - samples.positions[static_cast<std::size_t>(i * 65 + j)]).norm());
        }
    }
    CHECK(worst <= 1e-5);
    CHECK(worst <= 1e-12);  // in fact both are exact to rounding
}
