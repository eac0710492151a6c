#include "anthesis/implicit_euler.hpp"
#include "support/patches.hpp"

#include <catch2/catch.hpp>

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

TEST_CASE("mass_spring: spring Jacobians match finite differences when stretched") {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int n = 0; n < 20; ++n) {
        anthesis::Spring s{0, 1, anthesis::SpringType::Structural, 0.8, 150.0, 3.0};
        const Vec3 xa(u(rng), u(rng), u(rng));
        Vec3 xb = xa + Vec3(u(rng), u(rng), u(rng)).normalized() * (1.0 + 0.5 * std::abs(u(rng)));
        const Vec3 va(u(rng), u(rng), u(rng)), vb(u(rng), u(rng), u(rng));
        const auto sf = anthesis::spring_force(s, xa, xb, va, vb);
        const double h = 1e-6;
        for (int c = 0; c < 3; ++c) {
            Vec3 dx = Vec3::Zero();
            dx[c] = h;
            const Vec3 fd_v = (anthesis::spring_force(s, xa, xb, va + dx, vb).force -
                               anthesis::spring_force(s, xa, xb, va - dx, vb).force) /
                              (2 * h);
            // The damping term's dependence on x is left out of ∂f/∂x (Baraff–Witkin do the
            // same); compare the elastic part only.
            anthesis::Spring elastic = s;
            elastic.damping = 0.0;
            const Vec3 fd_elastic = (anthesis::spring_force(elastic, xa + dx, xb, va, vb).force -
                                     anthesis::spring_force(elastic, xa - dx, xb, va, vb).force) /
                                    (2 * h);
            CHECK((sf.dfdx.col(c) - fd_elastic).norm() < 1e-4);
            CHECK((sf.dfdv.col(c) - fd_v).norm() < 1e-6);
        }
    }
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
        anthesis::limit_stretch(net, tau, 50);
        anthesis::implicit_euler_step(unlimited, p, 1.0 / 30.0);
    }
    CHECK(unlimited.max_strain() > 2 * tau);  // without the limit it does stretch
    CHECK(net.max_strain() <= tau + 1e-3);
    for (int k = 0; k < 4; ++k) {
        CHECK(net.x[k] == patch.p[k]);  // the base stays on the receptacle
    }
}
