# fbv_verify: controllers, lemma checks on sampled states, simulation, case-study reproduction.
file(GLOB fbv_verify_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(fbv_verify ${fbv_verify_sources})
add_library(fbv::verify ALIAS fbv_verify)
target_link_libraries(fbv_verify PUBLIC fbv::clf PRIVATE PkgConfig::IPOPT nlohmann_json::nlohmann_json)
