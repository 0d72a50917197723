file(GLOB GRANSEG_VALIDATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(GRANSEG_VALIDATION_SOURCES)
  add_executable(granseg-validate ${GRANSEG_VALIDATION_SOURCES})
  target_link_libraries(granseg-validate PRIVATE granseg_engine CLI11::CLI11)
  # Defaults for the reference values and the gnuplot templates: the source tree's.
  target_compile_definitions(granseg-validate PRIVATE GRANSEG_REFERENCE_DIR="${CMAKE_SOURCE_DIR}/reference_data"
                                                      GRANSEG_REPORT_DIR="${CMAKE_SOURCE_DIR}/report")
endif()
