# The engine library: every .cpp under engine/ (headers hold the templated
# step loop; .cpp files hold I/O, scene preparation and analysis).
# The CGAL tessellation is a library of its own that links CGAL privately, so
# that CGAL's compile options (-frounding-math among them) stay out of the
# DEM step's translation units.
add_library(granseg_compacity STATIC ${CMAKE_CURRENT_SOURCE_DIR}/analysis/compacity.cpp)
target_include_directories(granseg_compacity PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granseg_compacity PRIVATE CGAL::CGAL)

file(GLOB_RECURSE GRANSEG_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM GRANSEG_ENGINE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/analysis/compacity.cpp)
add_library(granseg_engine STATIC ${GRANSEG_ENGINE_SOURCES})
# The batched contact law is vectorised across contacts only if its selects
# may evaluate both arms (no trap on a floating-point exception, no errno
# from a square root); neither option changes a result. No contraction into
# fused multiply-adds: AVX-512F has them, and its clone must round as the
# others do.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/contact/contact_batch.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-fno-math-errno;-ffp-contract=off")
target_include_directories(granseg_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# The build information (core/build_info.hpp), a library of its own so that a
# new revision recompiles one file.
add_library(granseg_build_info STATIC ${GRANSEG_BUILD_INFO_SOURCE})
target_include_directories(granseg_build_info PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(granseg_build_info granseg_revision)
target_link_libraries(granseg_engine PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json PkgConfig::TOMLPP OpenMP::OpenMP_CXX
                      granseg_compacity granseg_build_info)
