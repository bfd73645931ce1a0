file(GLOB ROTORHQ_APP_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/reproduce/*.cpp")
add_executable(rotorhq ${ROTORHQ_APP_SOURCES})
target_link_libraries(rotorhq PRIVATE rotorhq_ui rotorhq_sessions rotorhq_core CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(rotorhq PRIVATE ROTORHQ_VERSION="${PROJECT_VERSION}")
if(MPI_CXX_FOUND)
  target_link_libraries(rotorhq PRIVATE MPI::MPI_CXX)
  target_compile_definitions(rotorhq PRIVATE ROTORHQ_HAVE_MPI=1)
endif()
