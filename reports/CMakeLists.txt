# fbv_reports: JSON, Markdown and HTML (inline SVG) reports.
file(GLOB fbv_reports_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
# docs/result_schema.json compiled in (reports/result_schema.h); regenerated when the file changes.
set(fbv_result_schema_json ${PROJECT_SOURCE_DIR}/docs/result_schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${fbv_result_schema_json})
file(READ ${fbv_result_schema_json} FBV_RESULT_SCHEMA_TEXT)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/result_schema_text.cc.in ${CMAKE_CURRENT_BINARY_DIR}/result_schema_text.cc @ONLY)
add_library(fbv_reports ${fbv_reports_sources} ${CMAKE_CURRENT_BINARY_DIR}/result_schema_text.cc)
add_library(fbv::reports ALIAS fbv_reports)
target_link_libraries(fbv_reports PUBLIC fbv::verify nlohmann_json::nlohmann_json)
