# fbv_clf: models written once over the scalar type, min-type CLFs, problem files, PWA CLFs.
file(GLOB fbv_clf_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(fbv_clf ${fbv_clf_sources})
add_library(fbv::clf ALIAS fbv_clf)
target_link_libraries(fbv_clf PUBLIC fbv::bounds PRIVATE yaml-cpp CGAL::CGAL)
if(FBV_GCCJIT_HEADER)
  # Only clf/native_program.cc sees libgccjit (by full path: GCC's include folder must not be
  # put on the search path of other compilers).
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/native_program.cc PROPERTIES COMPILE_DEFINITIONS
    "FBV_HAVE_GCCJIT=1;FBV_GCCJIT_HEADER=\"${FBV_GCCJIT_HEADER}\";FBV_GCCJIT_LIBRARY=\"${FBV_GCCJIT_LIBRARY}\"")
  target_link_libraries(fbv_clf PRIVATE ${CMAKE_DL_LIBS})
endif()
