cmake_minimum_required(VERSION 3.22)
project(cryodrill VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CRYODRILL_WERROR "Treat warnings as errors" OFF)
option(CRYODRILL_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(CRYODRILL_NATIVE "Tune for this machine's CPU (-march=native)" OFF)

find_package(OpenMP REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# Warnings and the floating-point rules that keep results bit-for-bit
# reproducible: no fused multiply-add contraction, no fast-math.
# -fno-math-errno changes no value (sqrt is correctly rounded either way); it
# lets sqrt compile to one instruction instead of a call guarded for errno.
# -fno-trapping-math changes no value either (no code here traps on a
# floating-point exception); it lets the compiler compute both sides of a
# select, which the vectorized contact law (contact/contact_batch.cpp) needs.
add_library(cryodrill_options INTERFACE)
target_compile_options(cryodrill_options INTERFACE -Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno -fno-trapping-math
                                                   $<$<BOOL:${CRYODRILL_WERROR}>:-Werror>
                                                   $<$<BOOL:${CRYODRILL_NATIVE}>:-march=native>)
if(CRYODRILL_SANITIZE)
  target_compile_options(cryodrill_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(cryodrill_options INTERFACE -fsanitize=address,undefined)
endif()

# The built-in demo scenario is compiled in from scenarios/demo.toml.
set(DEMO_TOML ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/demo.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DEMO_TOML})
file(READ ${DEMO_TOML} CRYODRILL_DEMO_TOML)
configure_file(src/cryodrill/scenario/demo_scenario.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/demo_scenario.cpp @ONLY)

file(GLOB_RECURSE CRYODRILL_SOURCES CONFIGURE_DEPENDS src/cryodrill/*.cpp)
add_library(cryodrill ${CRYODRILL_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/generated/demo_scenario.cpp)
target_include_directories(cryodrill PUBLIC src)
target_link_libraries(cryodrill PUBLIC cryodrill_options OpenMP::OpenMP_CXX fmt::fmt
                      PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Eigen3::Eigen
                              NLopt::nlopt PkgConfig::CAIRO)

file(GLOB CRYODRILL_CLI_SOURCES CONFIGURE_DEPENDS app/*.cpp)
add_executable(cryodrill_cli ${CRYODRILL_CLI_SOURCES})
set_target_properties(cryodrill_cli PROPERTIES OUTPUT_NAME cryodrill)
target_link_libraries(cryodrill_cli PRIVATE cryodrill CLI11::CLI11)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
  add_subdirectory(bench)
endif()
