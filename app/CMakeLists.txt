file(GLOB GRANSEG_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(granseg ${GRANSEG_APP_SOURCES})
target_link_libraries(granseg PRIVATE granseg_engine CLI11::CLI11)
target_compile_definitions(granseg PRIVATE GRANSEG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
