# bounds-check: main.cc plus one <name>_command.cc per command (each registers itself).
file(GLOB fbv_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(bounds-check ${fbv_cli_sources})
target_link_libraries(bounds-check PRIVATE fbv::reports CLI11::CLI11 nlohmann_json::nlohmann_json)
