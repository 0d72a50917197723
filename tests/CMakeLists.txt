# One Boost.Test executable per test_*.cpp; each registered with ctest and
# labelled "fast" (runs in CI) or "slow" (name ends in _slow.cpp).
file(GLOB GRANSEG_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${GRANSEG_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE granseg_engine Boost::unit_test_framework)
  target_compile_definitions(${name} PRIVATE BOOST_TEST_DYN_LINK)
  target_compile_definitions(${name} PRIVATE GRANSEG_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_test(NAME ${name} COMMAND ${name} --log_level=message)
  if(name MATCHES "_slow$")
    set_tests_properties(${name} PROPERTIES LABELS slow)
  else()
    set_tests_properties(${name} PROPERTIES LABELS fast)
  endif()
endforeach()

# The command-line test runs the built program.
add_dependencies(test_cli granseg)
target_compile_definitions(test_cli PRIVATE GRANSEG_BINARY="$<TARGET_FILE:granseg>"
                                            GRANSEG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Every shipped scene and sweep case must parse.
target_compile_definitions(test_scene_file PRIVATE GRANSEG_EXPERIMENTS_DIR="${CMAKE_SOURCE_DIR}/experiments")

# The validation harness tests link the harness library and read the shipped references.
target_link_libraries(test_validation_harness PRIVATE granseg_validation)
target_compile_definitions(test_validation_harness PRIVATE GRANSEG_REFERENCE_DIR="${CMAKE_SOURCE_DIR}/reference_data")

# The results of record and the paper tier: the harness library, the shipped references, and the program.
target_link_libraries(test_paper_record PRIVATE granseg_validation)
add_dependencies(test_paper_record granseg)
target_compile_definitions(test_paper_record PRIVATE GRANSEG_REFERENCE_DIR="${CMAKE_SOURCE_DIR}/reference_data"
                                                     GRANSEG_REPORT_DIR="${CMAKE_SOURCE_DIR}/report"
                                                     GRANSEG_BINARY="$<TARGET_FILE:granseg>")
