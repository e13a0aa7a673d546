cmake_minimum_required(VERSION 3.18)
project(ltlplan VERSION 0.1.0 LANGUAGES CXX)

option(LTLPLAN_BUILD_TESTS "Build the GoogleTest suite" OFF)
option(LTLPLAN_BUILD_PYTHON "Build the pybind11 extension ltlplan._core" OFF)
option(LTLPLAN_WITH_OMPL "Build the OMPL planner backend (Debian libompl-dev)" OFF)
option(LTLPLAN_WERROR "Treat compiler warnings as errors" OFF)
option(LTLPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LTLPLAN_BUILD_FUZZERS "Build the libFuzzer targets (needs clang; implies the sanitizers)" OFF)
# The C++ package (shared + static library, headers, CMake config, ltlplan-run). Off in the Python
# wheel, which ships only the extension and ltlplan-run.
if(SKBUILD)
  set(_ltlplan_install_default OFF)
else()
  set(_ltlplan_install_default ON)
endif()
option(LTLPLAN_INSTALL "Build the shared library and install the C++ package (find_package(ltlplan))"
       ${_ltlplan_install_default})
option(LTLPLAN_BUILD_DOCS "Add the 'docs' target: the C++ API reference (Doxygen)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(yaml-cpp REQUIRED)
# stb_image (Debian libstb-dev) reads the images of occupancy grid maps.
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
include(GNUInstallDirs)

add_library(ltlplan_core STATIC
  cpp/src/geometry.cpp
  cpp/src/json_util.cpp
  cpp/src/map.cpp
  cpp/src/grid.cpp
  cpp/src/polygon.cpp
  cpp/src/decomposition.cpp
  cpp/src/collision.cpp
  cpp/src/dfa.cpp
  cpp/src/hoa.cpp
  cpp/src/product.cpp
  cpp/src/nearest.cpp
  cpp/src/stage_problem.cpp
  cpp/src/planner_registry.cpp
  cpp/src/rrt.cpp
  cpp/src/prm.cpp
  cpp/src/rrt_star.cpp
  cpp/src/rrt_connect.cpp
  cpp/src/path_shortening.cpp
  cpp/src/planner.cpp
  cpp/src/json_io.cpp
  cpp/src/visibility.cpp
  cpp/src/task_optimum.cpp
)
# In-tree names: ltlplan::core (the static library, which the tests, ltlplan-run and the extension
# link) and ltlplan::ltlplan / ltlplan::ltlplan_static as an installed package names them.
add_library(ltlplan::core ALIAS ltlplan_core)
add_library(ltlplan::ltlplan_static ALIAS ltlplan_core)
set_target_properties(ltlplan_core PROPERTIES OUTPUT_NAME ltlplan EXPORT_NAME ltlplan_static)
if(LTLPLAN_WITH_OMPL)
  find_package(ompl REQUIRED)
  target_sources(ltlplan_core PRIVATE cpp/src/ompl_backend.cpp)
  target_include_directories(ltlplan_core SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(ltlplan_core PRIVATE ${OMPL_LIBRARIES})
  target_compile_definitions(ltlplan_core PRIVATE LTLPLAN_WITH_OMPL)
  message(STATUS "ltlplan: OMPL ${OMPL_VERSION} backend enabled")
endif()
target_include_directories(ltlplan_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# nanoflann is used by the sources only (header-only, behind a pointer in sampling/nearest.hpp);
# nlohmann-json by the sources and the internal headers (json_formats.hpp, json_util.hpp,
# json_io.hpp) only: the public headers offer the formats as text and files;
# yaml-cpp and stb_image read occupancy grid maps (sources only).
target_link_libraries(ltlplan_core PUBLIC Eigen3::Eigen
                      PRIVATE fcl $<BUILD_INTERFACE:nanoflann::nanoflann> nlohmann_json::nlohmann_json yaml-cpp
                              ${STB_LIBRARY})
target_include_directories(ltlplan_core SYSTEM PRIVATE ${STB_INCLUDE_DIR})

set(LTLPLAN_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
    -Woverloaded-virtual -Wconversion -Wno-sign-conversion -Wno-float-conversion)
if(LTLPLAN_WERROR)
  list(APPEND LTLPLAN_WARNINGS -Werror)
endif()
target_compile_options(ltlplan_core PRIVATE ${LTLPLAN_WARNINGS})

if(LTLPLAN_SANITIZE OR LTLPLAN_BUILD_FUZZERS)
  set(LTLPLAN_SAN_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_compile_options(ltlplan_core PUBLIC $<BUILD_INTERFACE:${LTLPLAN_SAN_FLAGS}>)
  target_link_options(ltlplan_core PUBLIC $<BUILD_INTERFACE:${LTLPLAN_SAN_FLAGS}>)
endif()
if(LTLPLAN_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LTLPLAN_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  target_compile_options(ltlplan_core PUBLIC $<BUILD_INTERFACE:-fsanitize=fuzzer-no-link>)
  add_executable(fuzz_config cpp/fuzz/fuzz_config.cpp)
  target_link_libraries(fuzz_config PRIVATE ltlplan::core nlohmann_json::nlohmann_json)
  target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer)
endif()

add_executable(ltlplan-run cpp/apps/ltlplan_run.cpp)
target_link_libraries(ltlplan-run PRIVATE ltlplan::core nlohmann_json::nlohmann_json)
target_compile_options(ltlplan-run PRIVATE ${LTLPLAN_WARNINGS})

if(LTLPLAN_INSTALL)
  include(cmake/ltlplanPackage.cmake)
endif()
if(LTLPLAN_BUILD_DOCS)
  include(cmake/ltlplanDocs.cmake)
endif()

if(LTLPLAN_BUILD_PYTHON OR SKBUILD)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_core
    bindings/module.cpp
    bindings/bind_map.cpp
    bindings/bind_planning.cpp
  )
  target_link_libraries(_core PRIVATE ltlplan::core nlohmann_json::nlohmann_json)
  if(SKBUILD)
    install(TARGETS _core LIBRARY DESTINATION ltlplan)
    install(TARGETS ltlplan-run RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR})
  endif()
endif()

if(LTLPLAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_executable(ltlplan_tests
    tests/cpp/test_geometry.cpp
    tests/cpp/test_map.cpp
    tests/cpp/test_grid.cpp
    tests/cpp/test_polygon.cpp
    tests/cpp/test_decomposition.cpp
    tests/cpp/test_dfa.cpp
    tests/cpp/test_product.cpp
    tests/cpp/test_collision.cpp
    tests/cpp/test_nearest.cpp
    tests/cpp/test_planners.cpp
    tests/cpp/test_plan.cpp
    tests/cpp/test_channel.cpp
    tests/cpp/test_visit.cpp
    tests/cpp/test_shortening.cpp
    tests/cpp/test_visibility.cpp
    tests/cpp/test_task_optimum.cpp
    tests/cpp/test_hoa.cpp
    tests/cpp/test_library.cpp
  )
  target_link_libraries(ltlplan_tests PRIVATE ltlplan::core nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main
                        ${STB_LIBRARY})
  target_include_directories(ltlplan_tests SYSTEM PRIVATE ${STB_INCLUDE_DIR})
  target_compile_definitions(ltlplan_tests PRIVATE LTLPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  include(GoogleTest)
  gtest_discover_tests(ltlplan_tests DISCOVERY_TIMEOUT 60)
endif()

# nanoflann's templates trip -Wmaybe-uninitialized inside the library's own code.
set_source_files_properties(cpp/src/nearest.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
