# The validation harness: a library (claims, references, runner, report) that
# the tests link too, and the granseg-validate program.
file(GLOB GRANSEG_VALIDATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM GRANSEG_VALIDATION_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(granseg_validation STATIC ${GRANSEG_VALIDATION_SOURCES})
target_include_directories(granseg_validation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granseg_validation PUBLIC granseg_engine)
# The default record folder (results/record) and the sweep files the paper tier's figures list.
target_compile_definitions(granseg_validation PRIVATE GRANSEG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(granseg-validate main.cpp)
target_link_libraries(granseg-validate PRIVATE granseg_validation CLI11::CLI11)
# Defaults for the reference values and the gnuplot templates: the source tree's.
target_compile_definitions(granseg-validate PRIVATE GRANSEG_REFERENCE_DIR="${CMAKE_SOURCE_DIR}/reference_data"
                                                    GRANSEG_REPORT_DIR="${CMAKE_SOURCE_DIR}/report"
                                                    GRANSEG_RECORD_DIR="${CMAKE_SOURCE_DIR}/results/record")
