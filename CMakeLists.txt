cmake_minimum_required(VERSION 3.25)
project(anthesis VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ANTHESIS_WERROR "Treat warnings as errors" ON)
option(ANTHESIS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ANTHESIS_TSAN "Build with ThreadSanitizer (make test-tsan: the app core's tests)" OFF)
option(ANTHESIS_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; make fuzz)" OFF)
option(ANTHESIS_UNITY_BUILD "Unity builds of the tests, anthesis_io and the benchmarks (faster from clean)" ON)
option(ANTHESIS_BUILD_APP "Build the app, the headless renderer, tests and benchmarks"
       ${PROJECT_IS_TOP_LEVEL})

# ---- the simulation library: header-only ------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(anthesis_sim INTERFACE)
add_library(anthesis::sim ALIAS anthesis_sim)
target_include_directories(anthesis_sim INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anthesis_sim INTERFACE Eigen3::Eigen ccd)
target_compile_features(anthesis_sim INTERFACE cxx_std_20)

if(NOT ANTHESIS_BUILD_APP)
    return()
endif()

# ---- every dependency, found up front (scripts/install-deps.sh installs them) -----------
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(glm REQUIRED)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(OpenSubdiv 3.5 REQUIRED MODULE)  # cmake/FindOpenSubdiv.cmake: see why there
find_package(Catch2 2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GIF 5 REQUIRED)
find_package(ccd REQUIRED)
find_package(fcl REQUIRED)  # tests only: the exact checker is compared with FCL
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
find_package(TinyGLTF 2.7 REQUIRED)  # the animated glTF export (libtinygltf-dev)
target_link_libraries(anthesis_sim INTERFACE Threads::Threads)  # scenes run flowers in parallel
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

set(IMGUI_BACKENDS_DIR /usr/share/doc/libimgui-dev/examples/backends CACHE PATH
    "Dear ImGui backend sources (shipped by libimgui-dev)")
foreach(f imgui_impl_glfw.cpp imgui_impl_opengl3.cpp)
    if(NOT EXISTS ${IMGUI_BACKENDS_DIR}/${f})
        message(FATAL_ERROR
            "Dear ImGui backend source ${IMGUI_BACKENDS_DIR}/${f} is missing. libimgui-dev ships "
            "it under /usr/share/doc; images that drop /usr/share/doc lose it. Reinstall "
            "libimgui-dev with /usr/share/doc kept, or set -DIMGUI_BACKENDS_DIR=.")
    endif()
endforeach()

# ---- warnings and sanitizers for our own targets -----------------------------------------
add_library(anthesis_warnings INTERFACE)
target_compile_options(anthesis_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused
                       -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough)
if(ANTHESIS_WERROR)
    target_compile_options(anthesis_warnings INTERFACE -Werror)
endif()
if(ANTHESIS_SANITIZE)
    # -g1: line tables only. The reports keep their file:line frames, with less to write
    # and link than full debug info (and no variable tracking over the large instrumented
    # functions).
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                        -fno-omit-frame-pointer -g1)
    add_link_options(-fsanitize=address,undefined)
    # GCC 12's flow analysis under the sanitizers reports false "maybe uninitialized"
    # warnings inside libstdc++ (<regex>, std::function); the release build keeps them.
    target_compile_options(anthesis_warnings INTERFACE -Wno-maybe-uninitialized
                           -Wno-null-dereference)
endif()
if(ANTHESIS_TSAN)
    add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -g1)
    add_link_options(-fsanitize=thread)
    # GCC 12 under ThreadSanitizer reports a false "potential null pointer dereference"
    # inside nlohmann::json's diff(); the release build keeps the warning.
    target_compile_options(anthesis_warnings INTERFACE -Wno-null-dereference)
endif()
# make fuzz (build-fuzz): everything built for libFuzzer's coverage and under ASan+UBSan.
set(ANTHESIS_FUZZERS OFF)
if(ANTHESIS_FUZZ)
    if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
        set(ANTHESIS_FUZZERS ON)
        add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                            -fno-sanitize-recover=all -fno-omit-frame-pointer)
        add_link_options(-fsanitize=address,undefined)
    else()
        message(WARNING "ANTHESIS_FUZZ needs clang (CC=clang CXX=clang++): no fuzz targets")
    endif()
endif()

# ---- embedded assets ---------------------------------------------------------------------
include(cmake/embed.cmake)
set(ANTHESIS_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_assets.cpp)
anthesis_embed(${ANTHESIS_EMBEDDED}
    anthesis_default_preset ${CMAKE_CURRENT_SOURCE_DIR}/assets/presets/default.json
    anthesis_shader_petal_vert ${CMAKE_CURRENT_SOURCE_DIR}/shaders/petal.vert
    anthesis_shader_petal_frag ${CMAKE_CURRENT_SOURCE_DIR}/shaders/petal.frag
    anthesis_shader_overlay_vert ${CMAKE_CURRENT_SOURCE_DIR}/shaders/overlay.vert
    anthesis_shader_overlay_frag ${CMAKE_CURRENT_SOURCE_DIR}/shaders/overlay.frag
    anthesis_shader_seed_vert ${CMAKE_CURRENT_SOURCE_DIR}/shaders/seed.vert
    anthesis_shader_seed_frag ${CMAKE_CURRENT_SOURCE_DIR}/shaders/seed.frag
    anthesis_shader_common_glsl ${CMAKE_CURRENT_SOURCE_DIR}/shaders/common.glsl
    anthesis_shader_natural_vert ${CMAKE_CURRENT_SOURCE_DIR}/shaders/natural.vert
    anthesis_shader_natural_seed_vert ${CMAKE_CURRENT_SOURCE_DIR}/shaders/natural_seed.vert
    anthesis_shader_natural_floret_vert ${CMAKE_CURRENT_SOURCE_DIR}/shaders/natural_floret.vert
    anthesis_shader_natural_frag ${CMAKE_CURRENT_SOURCE_DIR}/shaders/natural.frag
    anthesis_shader_sky_vert ${CMAKE_CURRENT_SOURCE_DIR}/shaders/sky.vert
    anthesis_shader_sky_frag ${CMAKE_CURRENT_SOURCE_DIR}/shaders/sky.frag
    anthesis_shader_shadow_vert ${CMAKE_CURRENT_SOURCE_DIR}/shaders/shadow.vert
    anthesis_shader_shadow_frag ${CMAKE_CURRENT_SOURCE_DIR}/shaders/shadow.frag
    anthesis_shader_ground_shadow_frag ${CMAKE_CURRENT_SOURCE_DIR}/shaders/ground_shadow.frag)
add_library(anthesis_assets STATIC ${ANTHESIS_EMBEDDED})

# ---- presets and exporters (files live here, not in the library) --------------------------
add_library(anthesis_io STATIC src/io/atomic_file.cpp src/io/preset.cpp src/io/exporters.cpp
            src/io/gif_writer.cpp src/io/pov_writer.cpp src/io/scene.cpp src/io/obstacle_mesh.cpp
            src/io/gltf_writer.cpp)
target_include_directories(anthesis_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# One unity file: the readers and writers all instantiate nlohmann/json and the library.
set_target_properties(anthesis_io PROPERTIES UNITY_BUILD ${ANTHESIS_UNITY_BUILD}
                      UNITY_BUILD_BATCH_SIZE 0)
# The glTF writer (tinygltf, Eigen's eigensolver) compiles beside that unity file, on the
# other core, rather than after it.
set_source_files_properties(src/io/gltf_writer.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(anthesis_io PUBLIC anthesis::sim nlohmann_json::nlohmann_json
                      PRIVATE anthesis_assets PkgConfig::STB GIF::GIF TinyGLTF::TinyGLTF anthesis_warnings)

# ---- the renderer: GL calls, but linked to no GL library ----------------------------------
add_library(anthesis_render STATIC src/render/renderer.cpp src/render/natural_look.cpp
            src/render/camera.cpp
            src/render/image_target.cpp src/render/gltf_export.cpp)
target_include_directories(anthesis_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(anthesis_render SYSTEM PUBLIC ${OPENGL_INCLUDE_DIR})
target_link_libraries(anthesis_render PUBLIC anthesis::sim anthesis_io glm::glm
                      PRIVATE anthesis_assets anthesis_warnings)

# ---- headless: the renderer in an OSMesa context ------------------------------------------
add_library(anthesis_offscreen STATIC src/cli/offscreen.cpp)
target_link_libraries(anthesis_offscreen PUBLIC anthesis_render anthesis_io PkgConfig::OSMESA
                      PRIVATE anthesis_warnings)

add_executable(anthesis-render src/cli/main.cpp)
target_link_libraries(anthesis-render PRIVATE anthesis_offscreen CLI11::CLI11 anthesis_warnings)

# ---- the app: GLFW window, Dear ImGui panel --------------------------------------------
add_library(anthesis_imgui_backends STATIC ${IMGUI_BACKENDS_DIR}/imgui_impl_glfw.cpp
            ${IMGUI_BACKENDS_DIR}/imgui_impl_opengl3.cpp)
target_include_directories(anthesis_imgui_backends SYSTEM PUBLIC ${IMGUI_INCLUDE_DIRS}
                           ${IMGUI_INCLUDEDIR}/backends)
target_link_libraries(anthesis_imgui_backends PUBLIC PkgConfig::IMGUI glfw ${CMAKE_DL_LIBS})
if(ANTHESIS_SANITIZE)
    # ImGui 1.86's GL loader fills a 54-member union through its 53-entry pointer view:
    # in bounds of the union, but UBSan's bounds check flags it. Not our code to change.
    target_compile_options(anthesis_imgui_backends PRIVATE -fno-sanitize=bounds)
endif()

# The app's core without a window: the simulation worker, the document and its undo
# history, crash recovery. The app links it, and so do the tests (under ThreadSanitizer
# too: ANTHESIS_TSAN).
add_library(anthesis_app_core STATIC src/app/sim_worker.cpp src/app/editor.cpp
            src/app/recovery.cpp)
target_include_directories(anthesis_app_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(anthesis_app_core PUBLIC anthesis_io Threads::Threads PRIVATE anthesis_warnings)

add_executable(anthesis src/app/main.cpp src/app/input.cpp src/app/view_interaction.cpp
               src/app/jobs.cpp src/app/headless.cpp src/app/panel/panel.cpp
               src/app/panel/widgets.cpp src/app/panel/physics.cpp src/app/panel/timeline.cpp
               src/app/panel/collision.cpp src/app/panel/scene.cpp src/app/panel/dialogs.cpp)
# GCC 12 reports a false "potential null pointer dereference" in CLI11's string splitting
# (CLI/StringTools.hpp, CLI/Option.hpp) as inlined into the app's main(), since the library
# grew the sepal whorl (its inlining changed); the rest of the build keeps the warning.
set_source_files_properties(src/app/main.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
target_link_libraries(anthesis PRIVATE anthesis_app_core anthesis_render anthesis_io
                      anthesis_imgui_backends OpenGL::GL glfw CLI11::CLI11 PkgConfig::STB
                      anthesis_warnings)

# ---- tests -------------------------------------------------------------------------------
include(CTest)
include(Catch)
# The test files compile in a few unity groups (docs/RELIABILITY.md, "How long make test
# takes"): each file instantiates and optimises most of the simulation library again, which
# under the sanitizers costs minutes a file; a group does it once. The groups are balanced
# for two cores and keep related cases together; main.cpp (Catch's runner) stands alone.
set(ANTHESIS_TEST_GROUPS
    "geometry:tests/bezier_patch.cpp tests/forward_difference.cpp tests/opensubdiv.cpp tests/phyllotaxis.cpp tests/organs.cpp tests/growth_function.cpp tests/genetic_algorithm.cpp tests/mass_spring.cpp tests/venation.cpp tests/petal_spots.cpp"
    "growth:tests/kinematic_growth.cpp tests/bud.cpp tests/petal_physics.cpp tests/collision.cpp tests/collision_avoidance.cpp tests/obstacle.cpp tests/sepals.cpp"
    "files:tests/preset.cpp tests/exporters.cpp tests/render.cpp tests/pov.cpp tests/failures.cpp tests/gltf.cpp"
    "scenes:tests/scene.cpp tests/scene_io.cpp tests/scene_history.cpp"
    "lives:tests/determinism.cpp tests/properties.cpp tests/soak.cpp")
set(ANTHESIS_TEST_SOURCES tests/main.cpp)
# Under the sanitizers a group costs minutes whatever its size (the instrumented library is
# most of it), so there the five groups are compiled as two, one for each core.
set(ANTHESIS_SANITIZED_GROUP_geometry one)
set(ANTHESIS_SANITIZED_GROUP_growth two)
set(ANTHESIS_SANITIZED_GROUP_files two)
set(ANTHESIS_SANITIZED_GROUP_scenes one)
set(ANTHESIS_SANITIZED_GROUP_lives one)
foreach(group ${ANTHESIS_TEST_GROUPS})
    string(REPLACE ":" ";" parts "${group}")
    list(GET parts 0 name)
    list(GET parts 1 files)
    if(ANTHESIS_SANITIZE)
        set(name ${ANTHESIS_SANITIZED_GROUP_${name}})
    endif()
    separate_arguments(files UNIX_COMMAND "${files}")
    set_source_files_properties(${files} PROPERTIES UNITY_GROUP ${name})
    list(APPEND ANTHESIS_TEST_SOURCES ${files})
endforeach()
add_executable(anthesis-tests ${ANTHESIS_TEST_SOURCES})
set_source_files_properties(tests/main.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON
                            SKIP_PRECOMPILE_HEADERS ON)
if(ANTHESIS_SANITIZE)
    # Catch's runner (the whole of Catch's implementation) is not ours to check, and
    # instrumented it took 4.6 minutes to compile: built plainly, linked into the sanitized
    # suite as any uninstrumented library is.
    set_source_files_properties(tests/main.cpp PROPERTIES COMPILE_OPTIONS
                                "-fno-sanitize=all;-O1;-g0")
endif()
set_target_properties(anthesis-tests PROPERTIES UNITY_BUILD ${ANTHESIS_UNITY_BUILD}
                      UNITY_BUILD_MODE GROUP)
target_precompile_headers(anthesis-tests PRIVATE tests/support/precompiled.hpp)
target_include_directories(anthesis-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
target_compile_definitions(anthesis-tests PRIVATE
                           ANTHESIS_PRESET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/assets/presets"
                           ANTHESIS_SCENE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/assets/scenes")
target_link_libraries(anthesis-tests PRIVATE fcl anthesis_offscreen Catch2::Catch2 GIF::GIF PkgConfig::STB
                      OpenSubdiv::osdCPU TinyGLTF::TinyGLTF anthesis_warnings)
# The app's core without a window (tests/app_core.cpp): its own runner, so the
# ThreadSanitizer build (ANTHESIS_TSAN, make test-tsan) compiles it alone.
add_executable(anthesis-app-tests tests/main.cpp tests/app_core.cpp)
target_include_directories(anthesis-app-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
target_compile_definitions(anthesis-app-tests PRIVATE
                           ANTHESIS_PRESET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/assets/presets")
target_link_libraries(anthesis-app-tests PRIVATE anthesis_app_core Catch2::Catch2
                      anthesis_warnings)
catch_discover_tests(anthesis-app-tests TEST_SPEC "[app-core]" TEST_PREFIX "app-core: "
                     PROPERTIES LABELS quick)

# Where each case runs (docs/RELIABILITY.md, "Where each case runs"). Catch tags become CTest
# labels, one a group (Catch.cmake flattens PROPERTIES, so a list would not survive):
# [slow] cases (seconds to minutes in Release) get the label `slow` and a high COST, so
# that CTest starts them first and the short ones fill the other core; the rest are
# `quick` (make test-quick). [release-only] cases are not registered in the sanitizer
# build: each repeats, at a larger size, a code path that a case run there already covers.
if(ANTHESIS_SANITIZE)
    set(ANTHESIS_SPEC_SUFFIX "~[release-only]")
else()
    set(ANTHESIS_SPEC_SUFFIX "")
endif()
catch_discover_tests(anthesis-tests TEST_SPEC "~[slow]~[.]${ANTHESIS_SPEC_SUFFIX}"
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                     PROPERTIES LABELS quick)
catch_discover_tests(anthesis-tests TEST_SPEC "[slow]${ANTHESIS_SPEC_SUFFIX}"
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                     PROPERTIES LABELS slow COST 1000)

# ---- benchmarks --------------------------------------------------------------------------
add_executable(anthesis-bench bench/main.cpp bench/common.cpp bench/tessellate.cpp
               bench/physics.cpp bench/collision.cpp bench/frame.cpp bench/lifecycle.cpp
               bench/garden.cpp bench/memory.cpp bench/render.cpp bench/gltf.cpp)
target_include_directories(anthesis-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
target_compile_definitions(anthesis-bench PRIVATE
                           ANTHESIS_PRESET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/assets/presets")
# Two unity files (each benchmark file instantiates the whole simulation).
set_target_properties(anthesis-bench PROPERTIES UNITY_BUILD ${ANTHESIS_UNITY_BUILD}
                      UNITY_BUILD_BATCH_SIZE 5)
target_link_libraries(anthesis-bench PRIVATE anthesis::sim anthesis_io anthesis_offscreen benchmark::benchmark
                      OpenSubdiv::osdCPU anthesis_warnings)
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli.sh ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME failures COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/failures.sh
         ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(failures PROPERTIES TIMEOUT 300)

# ---- fuzzing: tests/fuzz (make fuzz), and its inputs replayed by the suite ----------------
# Each target's entry point gets a name of its own here, so one runner links all three.
add_executable(anthesis-fuzz-regress tests/fuzz/regress.cpp)
target_link_libraries(anthesis-fuzz-regress PRIVATE anthesis_warnings)
foreach(target fuzz_preset fuzz_scene fuzz_set)
    add_library(anthesis_${target}_regress OBJECT tests/fuzz/${target}.cpp)
    target_compile_definitions(anthesis_${target}_regress PRIVATE
                               ANTHESIS_FUZZ_ENTRY=anthesis_${target}
                               ANTHESIS_PRESET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/assets/presets")
    target_link_libraries(anthesis_${target}_regress PRIVATE anthesis_io anthesis_warnings)
    target_link_libraries(anthesis-fuzz-regress PRIVATE anthesis_${target}_regress anthesis_io)
    if(ANTHESIS_FUZZERS)
        add_executable(${target} tests/fuzz/${target}.cpp)
        target_compile_definitions(${target} PRIVATE
                                   ANTHESIS_PRESET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/assets/presets")
        target_link_libraries(${target} PRIVATE anthesis_io anthesis_warnings)
        target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    endif()
endforeach()
add_test(NAME fuzz_regress COMMAND anthesis-fuzz-regress ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz)
add_test(NAME format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/format.sh)
# No test case's name has a ';' (ctest would split it and run nothing).
add_test(NAME test_names COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_names.sh
         ${CMAKE_CURRENT_BINARY_DIR})
# Every library header compiles on its own, with the compiler and Eigen of this build (in
# the Release build only: what a header includes is the same under the sanitizers).
if(NOT ANTHESIS_SANITIZE)
    get_target_property(ANTHESIS_EIGEN_DIRS Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
    list(GET ANTHESIS_EIGEN_DIRS 0 ANTHESIS_EIGEN_DIR)
    add_test(NAME headers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/headers.sh
             ${CMAKE_CXX_COMPILER} ${ANTHESIS_EIGEN_DIR})
    # A minute or more of compiling (each header parses Eigen again): started first, beside
    # the unit cases, as the [slow] ones are.
    set_tests_properties(headers PROPERTIES COST 1000 LABELS "quick;script")
endif()
add_test(NAME app_smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/app_smoke.sh ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(app_smoke PROPERTIES RUN_SERIAL TRUE TIMEOUT 120)
add_test(NAME app_drag COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/app_drag.sh ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(app_drag PROPERTIES RUN_SERIAL TRUE TIMEOUT 120 SKIP_RETURN_CODE 77)
add_test(NAME app_ga COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/app_ga.sh ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(app_ga PROPERTIES RUN_SERIAL TRUE TIMEOUT 240 SKIP_RETURN_CODE 77)
add_test(NAME app_scene COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/app_scene.sh ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(app_scene PROPERTIES RUN_SERIAL TRUE TIMEOUT 240 SKIP_RETURN_CODE 77)
add_test(NAME app_fps COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/app_fps.sh ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(app_fps PROPERTIES RUN_SERIAL TRUE TIMEOUT 240 SKIP_RETURN_CODE 77)
add_test(NAME determinism COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/determinism.sh
         ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(determinism PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
# Labels (see catch_discover_tests above): the command-line scripts and the file checks are
# quick; the app's tests drive a window under Xvfb one at a time, and are left out of
# `make test-quick`.
set_tests_properties(cli failures fuzz_regress format determinism test_names
                     PROPERTIES LABELS "quick;script")
# The glTF export in Blender, the Khronos validator and Chromium (tests/gltf/consumers.sh):
# the Release build only (each consumer reads the file, not our instrumented code).
if(NOT ANTHESIS_SANITIZE AND NOT ANTHESIS_TSAN)
    add_test(NAME gltf_consumers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/gltf/consumers.sh
             ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(gltf_consumers PROPERTIES TIMEOUT 600 COST 900 LABELS "script")
    add_test(NAME app_gltf COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/app_gltf.sh
             ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(app_gltf PROPERTIES RUN_SERIAL TRUE TIMEOUT 240 SKIP_RETURN_CODE 77
                         LABELS "app")
endif()
add_test(NAME app_recovery COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/app_recovery.sh
         ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(app_recovery PROPERTIES RUN_SERIAL TRUE TIMEOUT 240 SKIP_RETURN_CODE 77)
set_tests_properties(app_smoke app_drag app_ga app_scene app_fps app_recovery PROPERTIES
                     LABELS "app")
