#include "anthesis/implicit_euler.hpp"
#include "support/patches.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <random>

using anthesis::NetParams;
using anthesis::PetalNet;
using anthesis::Vec3;

TEST_CASE("mass_spring: the net has the thesis's springs and a pinned base") {
    std::mt19937_64 rng(3);
    const PetalNet net =
        PetalNet::from_patch(anthesis::testing::random_patch(rng), 1.6, NetParams{});
    int structural = 0, shear = 0, flexion = 0;
    for (const auto& s : net.springs) {
        structural += s.type == anthesis::SpringType::Structural;
        shear += s.type == anthesis::SpringType::Shear;
        flexion += s.type == anthesis::SpringType::Flexion;
        CHECK(s.rest == Approx((net.x[s.a] - net.x[s.b]).norm()));
    }
    CHECK(structural == 24);  // 4 rows × 3 + 4 columns × 3
    CHECK(shear == 18);       // 9 cells × 2
    CHECK(flexion == 16);     // 4 × 2 along rows + 4 × 2 along columns
    for (int k = 0; k < 16; ++k) {
        CHECK(net.pinned[k] == (k < 4));
        CHECK(net.mass[k] == Approx(0.1));
    }
    CHECK(net.max_strain() == Approx(0.0).margin(1e-12));
}

namespace {

// Central differences of the elastic spring force in x_a and of the full force in v_a,
// against the analytic blocks, relative to the blocks' size.
void check_jacobian(const anthesis::Spring& s, const Vec3& xa, const Vec3& xb, const Vec3& va,
                    const Vec3& vb) {
    const auto sf = anthesis::spring_force(s, xa, xb, va, vb);
    anthesis::Spring elastic = s;
    elastic.damping = 0.0;
    const double len = (xb - xa).norm();
    const double h = 1e-5 * std::max(len, 1e-3);
    Eigen::Matrix3d fd_x, fd_v;
    for (int c = 0; c < 3; ++c) {
        Vec3 dx = Vec3::Zero();
        dx[c] = h;
        fd_x.col(c) = (anthesis::spring_force(elastic, xa + dx, xb, va, vb).force -
                       anthesis::spring_force(elastic, xa - dx, xb, va, vb).force) /
                      (2 * h);
        fd_v.col(c) = (anthesis::spring_force(s, xa, xb, va + dx, vb).force -
                       anthesis::spring_force(s, xa, xb, va - dx, vb).force) /
                      (2 * h);
    }
    INFO("length " << len << ", rest " << s.rest);
    CHECK((sf.dfdx - fd_x).norm() <= 1e-6 * sf.dfdx.norm());
    CHECK((sf.dfdv - fd_v).norm() <= 1e-6 * std::max(sf.dfdv.norm(), 1e-12));
    // What the integrator uses is negative semi-definite, stretched or compressed.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(sf.dfdx_definite);
    CHECK(eig.eigenvalues().maxCoeff() <= 1e-9 * s.stiffness);
}

}  // namespace

TEST_CASE("mass_spring: spring Jacobians match finite differences") {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int n = 0; n < 20; ++n) {
        const Vec3 xa(u(rng), u(rng), u(rng));
        const Vec3 dir = Vec3(u(rng), u(rng), u(rng)).normalized();
        const Vec3 va(u(rng), u(rng), u(rng)), vb(u(rng), u(rng), u(rng));
        const anthesis::Spring s{0, 1, anthesis::SpringType::Structural, 0.8, 150.0, 3.0};
        SECTION("stretched") {
            check_jacobian(s, xa, xa + dir * (0.9 + 0.5 * std::abs(u(rng))), va, vb);
        }
        SECTION("compressed") {
            check_jacobian(s, xa, xa + dir * (0.1 + 0.6 * std::abs(u(rng))), va, vb);
        }
        SECTION("near zero length") {
            check_jacobian(s, xa, xa + dir * 1e-4, va, vb);
        }
        SECTION("zero rest length, near zero length (the merged base)") {
            anthesis::Spring merged = s;
            merged.rest = 0.0;
            check_jacobian(merged, xa, xa + dir * 1e-7, va, vb);
        }
    }
}

TEST_CASE(
    "mass_spring: a compressed spring's exact Jacobian is indefinite, the clamped one is not") {
    const anthesis::Spring s{0, 1, anthesis::SpringType::Structural, 1.0, 100.0, 0.0};
    const auto sf =
        anthesis::spring_force(s, Vec3::Zero(), Vec3(0.5, 0, 0), Vec3::Zero(), Vec3::Zero());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> exact(sf.dfdx), clamped(sf.dfdx_definite);
    CHECK(exact.eigenvalues().maxCoeff() == Approx(100.0));  // k·(L0/|L| − 1) transverse
    CHECK(clamped.eigenvalues().maxCoeff() == Approx(0.0).margin(1e-12));
}

TEST_CASE("implicit_euler: a hanging mass settles where its spring balances gravity") {
    // One free mass under a pinned one: equilibrium stretch m·g/k.
    PetalNet net;
    for (int k = 0; k < 16; ++k) {
        net.x[k] = Vec3(0, 0, 0);
        net.v[k].setZero();
        net.mass[k] = 1.0;
        net.external[k].setZero();
        net.pinned[k] = true;
    }
    net.pinned[5] = false;
    net.x[5] = Vec3(0, 0, -1.0);
    net.springs.push_back({0, 5, anthesis::SpringType::Structural, 1.0, 500.0, 5.0});
    NetParams p;
    p.gravity = Vec3(0, 0, -981.0);
    for (int step = 0; step < 2000; ++step) {
        anthesis::implicit_euler_step(net, p, 0.01);
    }
    CHECK(net.x[5].z() == Approx(-1.0 - 981.0 / 500.0).epsilon(1e-6));
    CHECK(net.x[0].norm() == 0.0);  // pinned points never move
}

TEST_CASE("implicit_euler: stays stable where explicit Euler blows up") {
    const anthesis::BezierPatch patch = anthesis::testing::lanceolate_base_patch();
    NetParams p;
    p.structural.stiffness = 1e5;
    p.shear.stiffness = 5e4;
    p.flexion.stiffness = 2e4;
    PetalNet implicit = PetalNet::from_patch(patch, 0.5, p);
    PetalNet explicit_net = implicit;
    implicit.v[14] = explicit_net.v[14] = Vec3(50, 0, 0);  // a flick at the tip
    const double h = 1.0 / 30.0;  // one frame at 30 fps, far above 2·√(m/k) ≈ 0.0014 s
    for (int step = 0; step < 60; ++step) {
        anthesis::implicit_euler_step(implicit, p, h);
        anthesis::symplectic_euler_step(explicit_net, p, h);
    }
    double implicit_speed = 0, explicit_speed = 0;
    bool explicit_finite = true;
    for (int k = 0; k < 16; ++k) {
        implicit_speed = std::max(implicit_speed, implicit.v[k].norm());
        explicit_speed = std::max(explicit_speed, explicit_net.v[k].norm());
        explicit_finite = explicit_finite && explicit_net.v[k].allFinite();
    }
    INFO("implicit " << implicit_speed << " cm/s, explicit " << explicit_speed << " cm/s");
    CHECK(std::isfinite(implicit_speed));
    CHECK(implicit_speed < 100.0);
    CHECK((!explicit_finite || explicit_speed > 1e6));  // explicit Euler diverged
}

TEST_CASE("implicit_euler: Provot's limit leaves no spring longer than (1 + tau) L0") {
    const anthesis::BezierPatch patch = anthesis::testing::lanceolate_base_patch();
    NetParams p;
    p.structural.stiffness = 50.0;  // soft: gravity alone stretches it far
    p.shear.stiffness = 20.0;
    p.flexion.stiffness = 10.0;
    PetalNet net = PetalNet::from_patch(patch, 2.0, p);
    PetalNet unlimited = net;
    const double tau = 0.1;
    for (int step = 0; step < 30; ++step) {
        anthesis::implicit_euler_step(net, p, 1.0 / 30.0);
        anthesis::limit_stretch(net, tau, patch.p);
        anthesis::implicit_euler_step(unlimited, p, 1.0 / 30.0);
    }
    CHECK(unlimited.max_strain() > 2 * tau);  // without the limit it does stretch
    CHECK(net.max_strain() <= tau + 1e-12);
    for (int k = 0; k < 4; ++k) {
        CHECK(net.x[k] == patch.p[k]);  // the base stays on the receptacle
    }
}

namespace {

double total_energy(const PetalNet& net, const NetParams& p) {
    double e = net.kinetic_energy() + net.elastic_energy();
    for (int k = 0; k < 16; ++k) {
        if (!net.pinned[k]) {
            e -= net.mass[k] * p.gravity.dot(net.x[k]);
        }
    }
    return e;
}

}  // namespace

TEST_CASE("implicit_euler: stable from stiffness 1 to 1e6, steps 1e-4 to 1 s, masses 1e-3 to 10") {
    // Corners of the range and its middle; 10,000 steps each from a jolted net under
    // gravity. Implicit Euler stays finite with energy bounded by where it started;
    // explicit Euler at the stiff end diverges.
    struct Case {
        double k, h, m;
    };
    std::vector<Case> cases;
    for (double k : {1.0, 1e6}) {
        for (double h : {1e-4, 1.0}) {
            for (double m : {1e-3, 10.0}) {
                cases.push_back({k, h, m});
            }
        }
    }
    cases.push_back({1e3, 1e-2, 1.0});
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    for (const Case& c : cases) {
        NetParams p;
        for (auto* t : {&p.structural, &p.shear, &p.flexion}) {
            t->stiffness = c.k;
            t->damping = 0.0;
        }
        p.viscous_damping = 0.0;
        PetalNet net =
            PetalNet::from_patch(anthesis::testing::lanceolate_base_patch(), 16 * c.m, p);
        for (int k = 4; k < 16; ++k) {
            net.x[k] += Vec3(u(rng), u(rng), u(rng));
        }
        const double e0 = total_energy(net, p);
        double worst = e0, early = e0, late = -1e300;
        bool finite = true;
        for (int step = 0; step < 10000 && finite; ++step) {
            anthesis::implicit_euler_step(net, p, c.h);
            for (int k = 0; k < 16; ++k) {
                finite = finite && net.x[k].allFinite() && net.v[k].allFinite();
            }
            const double e = total_energy(net, p);
            worst = std::max(worst, e);
            (step < 1000 ? early : late) = std::max(step < 1000 ? early : late, e);
        }
        INFO("k " << c.k << ", h " << c.h << ", m " << c.m << ": energy " << e0 << " -> max "
                  << worst << " (first 1000 steps " << early << ", after " << late << ")");
        CHECK(finite);
        // Bounded: a single linearised step may overshoot a strongly non-linear jolt, but
        // the energy never exceeds a few times its start and does not keep growing.
        CHECK(worst <= 10 * std::abs(e0) + 1e-12);
        CHECK(late <= early * (1 + 1e-9) + 1e-12);
    }
    // The stiff end with explicit Euler: k = 1e6, m = 1e-3, h = 1e-2 ≫ 2·√(m/k) ≈ 6e-5 s.
    NetParams p;
    for (auto* t : {&p.structural, &p.shear, &p.flexion}) {
        t->stiffness = 1e6;
        t->damping = 0.0;
    }
    p.viscous_damping = 0.0;
    PetalNet net = PetalNet::from_patch(anthesis::testing::lanceolate_base_patch(), 16e-3, p);
    for (int k = 4; k < 16; ++k) {
        net.x[k] += Vec3(u(rng), u(rng), u(rng));
    }
    const double e0 = total_energy(net, p);
    bool diverged = false;
    for (int step = 0; step < 10000 && !diverged; ++step) {
        anthesis::symplectic_euler_step(net, p, 1e-2);
        const double e = total_energy(net, p);
        diverged = !std::isfinite(e) || e > 1e6 * std::abs(e0);
    }
    CHECK(diverged);
}
