// assert_near: compares vectors and reports which entry differs and by how much.
#pragma once

#include "anthesis/bezier_patch.hpp"

#include <catch2/catch.hpp>

#include <sstream>
#include <string>

namespace anthesis::testing {

inline void assert_near(const Vec3& actual, const Vec3& expected, double tolerance,
                        const std::string& what) {
    const double error = (actual - expected).norm();
    if (!(error <= tolerance)) {
        std::ostringstream msg;
        msg << what << ": got (" << actual.transpose() << "), expected (" << expected.transpose()
            << "), |difference| = " << error << " > " << tolerance;
        FAIL(msg.str());
    }
}

}  // namespace anthesis::testing
