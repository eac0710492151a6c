// The test files' precompiled header (CMakeLists.txt): the large headers most of them
// include (Catch, Eigen, nlohmann/json, the simulation and the preset reader), parsed once
// a build instead of once a unity group. Each test file still includes what it uses.
#pragma once

#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "anthesis/scene.hpp"
#include "anthesis/simulation.hpp"
#include "io/preset.hpp"
