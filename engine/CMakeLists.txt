# The engine library: every .cpp under engine/ (headers hold the templated
# step loop; .cpp files hold I/O, scene preparation and analysis).
file(GLOB_RECURSE GRANSEG_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(granseg_engine STATIC ${GRANSEG_ENGINE_SOURCES})
target_include_directories(granseg_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(granseg_engine PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json PkgConfig::TOMLPP OpenMP::OpenMP_CXX)
