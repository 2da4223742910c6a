# fbv_reports: JSON, Markdown and HTML (inline SVG) reports.
file(GLOB fbv_reports_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(fbv_reports ${fbv_reports_sources})
add_library(fbv::reports ALIAS fbv_reports)
target_link_libraries(fbv_reports PUBLIC fbv::verify nlohmann_json::nlohmann_json)
