#include "anthesis/growth_function.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

using anthesis::CubicGrowth;
using anthesis::GrowthFunction;
using anthesis::LogisticGrowth;

namespace {

// Classic fourth-order Runge–Kutta for dz/dt = f(t, z) from (t0, z0) to t1.
double rk4(const std::function<double(double, double)>& f, double t0, double z0, double t1,
           double h = 1e-3) {
    double t = t0, z = z0;
    const int n = static_cast<int>(std::ceil((t1 - t0) / h));
    const double step = (t1 - t0) / n;
    for (int i = 0; i < n; ++i) {
        const double k1 = f(t, z);
        const double k2 = f(t + step / 2, z + step / 2 * k1);
        const double k3 = f(t + step / 2, z + step / 2 * k2);
        const double k4 = f(t + step, z + step * k3);
        z += step / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        t += step;
    }
    return z;
}

}  // namespace

TEST_CASE("growth_function: logistic closed form agrees with RK4 of eq. 5.6") {
    const LogisticGrowth g(0.05, 3.0, 0.8);
    for (double t : {0.5, 2.0, 5.0, 8.0, 15.0}) {
        const double z = rk4([&g](double, double zz) { return g.derivative(zz); }, 0.0, 0.05, t);
        CHECK(g.at(t).value == Approx(z).margin(1e-6));
        CHECK(g.at(t).rate == Approx(g.derivative(g.at(t).value)).margin(1e-12));
        const double h = 1e-5;
        CHECK(g.at(t).change_rate ==
              Approx((g.at(t + h).rate - g.at(t - h).rate) / (2 * h)).margin(1e-6));
    }
    // It tends to z_max and never passes it.
    CHECK(g.at(60.0).value == Approx(3.0).margin(1e-9));
    CHECK(g.at(60.0).value <= 3.0);
}

TEST_CASE(
    "growth_function: the thesis function agrees with RK4 of eq. 5.10, growing and declining") {
    for (auto [initial, final_value, rate] :
         {std::tuple{1.0, 3.0, 1.1}, std::tuple{3.0, 1.2, 0.9}}) {
        const GrowthFunction g(initial, final_value, rate);
        const double z0 = g.at(0.0).value;
        CHECK(z0 == Approx(initial).margin(1e-12));  // growth starts at the initial value
        for (double t : {1.0, 4.0, 7.0, 12.0, 25.0}) {
            const double z =
                rk4([&g](double tt, double zz) { return g.derivative(tt, zz); }, 0.0, z0, t);
            INFO("initial " << initial << ", final " << final_value << ", t " << t);
            CHECK(g.at(t).value == Approx(z).margin(1e-6));
            const double h = 1e-5;
            CHECK(g.at(t).rate ==
                  Approx((g.at(t + h).value - g.at(t - h).value) / (2 * h)).margin(1e-7));
            CHECK(g.at(t).change_rate ==
                  Approx((g.at(t + h).rate - g.at(t - h).rate) / (2 * h)).margin(1e-6));
        }
    }
}

TEST_CASE("growth_function: declining channels decline monotonically") {
    const GrowthFunction g(2.0, 0.5, 0.7);  // final below initial: flatter petals
    double last = g.at(0.0).value;
    for (int i = 1; i <= 400; ++i) {
        const double v = g.at(i * 0.1).value;
        REQUIRE(v <= last);
        REQUIRE(g.at(i * 0.1).rate <= 0.0);
        last = v;
    }
    CHECK(last == Approx(0.5).margin(1e-6));
    CHECK(g.progress(40.0) == Approx(1.0).margin(1e-6));
    CHECK(g.progress(0.0) == Approx(0.0).margin(1e-2));
}

TEST_CASE("growth_function: Prusinkiewicz's cubic reaches x_max at T, and its change rate jumps") {
    const double x_min = 0.5, x_max = 2.5, T = 4.0, dx = x_max - x_min;
    const CubicGrowth c(x_min, x_max, T);
    CHECK(c.at(0.0).value == Approx(x_min));
    CHECK(c.at(T).value == Approx(x_max));
    CHECK(c.at(T + 3.0).value == Approx(x_max));
    CHECK(c.at(0.0).rate == Approx(0.0).margin(1e-12));
    CHECK(c.at(T - 1e-9).rate == Approx(0.0).margin(1e-8));
    CHECK(c.at(T / 2).rate == Approx(1.5 * dx / T));  // the peak rate 3Δx/(2T) at T/2
    // Its value is the integral of its rate (RK4 of dx/dt = rate(t)).
    const double x = rk4([&c](double t, double) { return c.at(t).rate; }, 0.0, x_min, 3.0);
    CHECK(c.at(3.0).value == Approx(x).margin(1e-6));
    // The change rate: largest at both ends, and a jump from −6Δx/T² to 0 at T.
    CHECK(c.at(1e-9).change_rate == Approx(6 * dx / (T * T)).epsilon(1e-6));
    CHECK(c.at(T - 1e-9).change_rate == Approx(-6 * dx / (T * T)).epsilon(1e-6));
    CHECK(c.at(T + 1e-9).change_rate == 0.0);
}

TEST_CASE("growth_function: chained cycles join smoothly") {
    GrowthFunction g(1.0, 3.0, 1.2);  // first cycle: +2 at 1.2/s
    const double t1 = 14.0, t2 = 30.0;
    g.add_cycle(t1, 1.5, 1.0);  // the next day: +1.5, starting where the first ended
    g.add_cycle(t2, 1.0, 0.9);
    const double peak = std::max({1.2 * 2.0 / 4, 1.0 * 1.5 / 4, 0.9 * 1.0 / 4});
    for (double tj : {t1, t2}) {
        const double eps = 1e-9;
        const auto before = g.at(tj - eps), after = g.at(tj);
        INFO("junction at " << tj);
        CHECK(after.value == Approx(before.value).margin(1e-6));
        CHECK(std::abs(after.rate - before.rate) < 0.01 * peak);
    }
    // The last cycle's maximum is the next cycle's minimum: the total is the sum.
    CHECK(g.final_value() == Approx(g.at(t2).value + 1.0));
    CHECK(g.at(60.0).value == Approx(1.0 + 2.0 + 1.5 + 1.0).margin(0.01));
}

TEST_CASE("growth_function: a change mid-growth keeps the value continuous") {
    GrowthFunction g(1.0, 3.0, 0.8);
    const double tc = 8.0;
    const double before = g.at(tc - 1e-9).value;
    g.change(tc, 4.0, 1.5);  // new final value, new rate
    CHECK(g.at(tc).value == Approx(before).margin(1e-6));
    CHECK(g.final_value() == 4.0);
    CHECK(g.at(tc + 30.0).value == Approx(4.0).margin(1e-6));
    // Before the change nothing moved.
    const GrowthFunction original(1.0, 3.0, 0.8);
    CHECK(g.at(5.0).value == original.at(5.0).value);

    // Lowering the final value below the current one declines from where it is.
    GrowthFunction h(1.0, 3.0, 0.8);
    const double v = h.at(12.0).value;
    h.change(12.0, 0.5, 1.0);
    CHECK(h.at(12.0).value == Approx(v).margin(1e-6));
    CHECK(h.at(13.0).value < v);
    CHECK(h.at(60.0).value == Approx(0.5).margin(1e-6));

    // Changing again later rewrites only the future.
    h.change(20.0, 2.0, 1.0);
    CHECK(h.at(15.0).value > 0.5);
    CHECK(h.at(80.0).value == Approx(2.0).margin(1e-6));
}

TEST_CASE("growth_function: bad parameters are refused") {
    CHECK_THROWS_AS(GrowthFunction(1.0, NAN, 1.0), std::invalid_argument);
    CHECK_THROWS_AS(GrowthFunction(1.0, 2.0, -1.0), std::invalid_argument);
    CHECK_THROWS_AS(CubicGrowth(0.0, 1.0, 0.0), std::invalid_argument);
    CHECK_THROWS_AS(LogisticGrowth(0.0, 1.0, 1.0), std::invalid_argument);
    const GrowthFunction flat(2.0, 2.0, 1.0);
    CHECK(flat.at(5.0).value == 2.0);
    CHECK(flat.at(5.0).rate == 0.0);
    CHECK(flat.progress(5.0) == 0.0);
}
