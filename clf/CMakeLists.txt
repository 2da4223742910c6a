# fbv_clf: models written once over the scalar type, min-type CLFs, problem files, PWA CLFs.
file(GLOB fbv_clf_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(fbv_clf ${fbv_clf_sources})
add_library(fbv::clf ALIAS fbv_clf)
target_link_libraries(fbv_clf PUBLIC fbv::bounds PRIVATE yaml-cpp CGAL::CGAL)
