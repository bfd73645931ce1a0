# One GoogleTest executable per library area; each is registered with ctest through gtest_discover_tests.
include(GoogleTest)

function(rotorhq_add_test_suite name dir)
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp")
  if(_srcs)
    add_executable(${name} ${_srcs})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main fmt::fmt)
    target_compile_definitions(${name} PRIVATE ROTORHQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endfunction()

# The design-problem tests need the built-in ADS-33 charts, which the sessions library reads.
rotorhq_add_test_suite(rotorhq_core_tests core rotorhq_core rotorhq_sessions)
rotorhq_add_test_suite(rotorhq_sessions_tests sessions rotorhq_sessions)
rotorhq_add_test_suite(rotorhq_ui_tests ui rotorhq_ui)
# The executable's own library-free pieces (the SVG writer of the reproductions), compiled in directly.
rotorhq_add_test_suite(rotorhq_cli_tests src rotorhq_core)
if(TARGET rotorhq_cli_tests)
  # The report's chart SVG with the built-in charts (sessions) and the ui's axis symbols.
  target_sources(rotorhq_cli_tests PRIVATE "${PROJECT_SOURCE_DIR}/src/svg.cpp"
                 "${PROJECT_SOURCE_DIR}/src/report_chart_svg.cpp")
  target_link_libraries(rotorhq_cli_tests PRIVATE rotorhq_ui rotorhq_sessions)
endif()

# The unit-test executables of the libraries, as one target (what the sanitizer build of .ci/test builds).
add_custom_target(rotorhq_unit_tests)
add_dependencies(rotorhq_unit_tests rotorhq_core_tests rotorhq_sessions_tests rotorhq_ui_tests)

# Include direction: no file includes a header of a layer above its own (core sub-layers, sessions,
# ui sub-layers; the order is in the script).
add_test(NAME include_layers
         COMMAND ${CMAKE_COMMAND} -DROTORHQ_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake")

# End-to-end checks drive the real binary (scripts under tests/e2e).
file(GLOB _e2e CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.sh")
foreach(script ${_e2e})
  get_filename_component(_n "${script}" NAME_WE)
  add_test(NAME e2e.${_n} COMMAND bash "${script}" "$<TARGET_FILE:rotorhq>" "${PROJECT_SOURCE_DIR}")
  set_tests_properties(e2e.${_n} PROPERTIES TIMEOUT 300)
endforeach()
# The workbench-safety script waits for several optimizer iterations of the full model.
if(TEST e2e.tui_safety)
  set_tests_properties(e2e.tui_safety PROPERTIES TIMEOUT 600)
endif()
# The study checks run the grid under mpirun too when rotorhq was built with MPI.
if(TEST e2e.study AND MPI_CXX_FOUND AND ROTORHQ_MPIEXEC)
  set_tests_properties(e2e.study PROPERTIES ENVIRONMENT "ROTORHQ_MPIEXEC=${ROTORHQ_MPIEXEC}")
endif()
