add_executable(bounds-check main.cc)
target_link_libraries(bounds-check PRIVATE fbv::bounds CLI11::CLI11 nlohmann_json::nlohmann_json)
