# The core, one static library per sub-layer, each linking only the layers below it:
#   rotorhq_core_model     the flight-dynamics model (aircraft, rotor, FCS, state layout)
#   rotorhq_core_analysis  trim, linearization, simulation, modes, fits        -> model
#   rotorhq_core_hq        the ADS-33 library (charts, metrics, response type) -> analysis
#   rotorhq_core_design    design variables, the problem, its gradients        -> hq
#   rotorhq_core_optimize  settings, records, the optimizer and its worker     -> design
# rotorhq_core links them all, so the rest of the build depends on the core as one target. No ncurses
# and no file formats here. Sources are globbed per sub-folder so that parallel
# work on different sub-models never edits this file. Since the source root is a public include path,
# the targets alone cannot stop an upward #include: tests/check_layers.cmake (ctest include_layers)
# does.
function(rotorhq_core_layer layer)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "PUBLIC;PRIVATE")
  file(GLOB ROTORHQ_CORE_${layer}_SOURCES CONFIGURE_DEPENDS
       "${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp")
  add_library(rotorhq_core_${layer} STATIC ${ROTORHQ_CORE_${layer}_SOURCES})
  target_include_directories(rotorhq_core_${layer} PUBLIC "${PROJECT_SOURCE_DIR}")
  target_link_libraries(rotorhq_core_${layer} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
endfunction()

rotorhq_core_layer(model PUBLIC Eigen3::Eigen PRIVATE fmt::fmt)
rotorhq_core_layer(analysis
  PUBLIC rotorhq_core_model
  PRIVATE SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
          fmt::fmt Threads::Threads)
rotorhq_core_layer(hq PUBLIC rotorhq_core_analysis PRIVATE fmt::fmt)
rotorhq_core_layer(design PUBLIC rotorhq_core_hq PRIVATE fmt::fmt Threads::Threads)
rotorhq_core_layer(optimize PUBLIC rotorhq_core_design PRIVATE NLopt::nlopt fmt::fmt Threads::Threads)

add_library(rotorhq_core INTERFACE)
target_link_libraries(rotorhq_core INTERFACE rotorhq_core_optimize)
