cmake_minimum_required(VERSION 3.20)
project(granseg VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Portable x86-64: no -march=native, so a binary built here runs on any x86-64.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(Boost REQUIRED COMPONENTS unit_test_framework)
find_package(OpenMP REQUIRED)
# The tests are built by default; declared before CGAL, whose package
# declares the same option with OFF (CGAL_add_test.cmake).
option(BUILD_TESTING "Build the tests" ON)
# Radical Voronoi tessellation (engine/analysis/compacity.cpp); Debian libcgal-dev.
find_package(CGAL REQUIRED)

# Revision and compiler recorded in every summary.json: regenerated at every
# build, not only at configure time, so that a commit is stamped correctly.
set(GRANSEG_BUILD_INFO_SOURCE ${CMAKE_BINARY_DIR}/generated/build_info.cpp)
set(GRANSEG_BUILD_INFO_ARGS -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${GRANSEG_BUILD_INFO_SOURCE}
    "-DGRANSEG_COMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
    "-DGRANSEG_FLAGS=${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE}" -DGRANSEG_BUILD_TYPE=${CMAKE_BUILD_TYPE})
execute_process(COMMAND ${CMAKE_COMMAND} ${GRANSEG_BUILD_INFO_ARGS} -P ${CMAKE_SOURCE_DIR}/scripts/build_info.cmake)
add_custom_target(granseg_revision
                  COMMAND ${CMAKE_COMMAND} ${GRANSEG_BUILD_INFO_ARGS} -P ${CMAKE_SOURCE_DIR}/scripts/build_info.cmake
                  BYPRODUCTS ${GRANSEG_BUILD_INFO_SOURCE} COMMENT "Stamping the git revision")

add_subdirectory(engine)
add_subdirectory(app)
add_subdirectory(validation)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
