include(GoogleTest)
# Every tests/<folder>/<unit>_test.cc is one gtest executable, linked with the library of its folder
# (and everything below it) plus MPFR for high-precision oracles. A test whose name contains
# "_slow_" gets the label "slow".
set(fbv_dep_bounds fbv::bounds)
set(fbv_dep_clf fbv::clf)
set(fbv_dep_verify fbv::verify)
set(fbv_dep_reports fbv::reports)
set(fbv_dep_cli fbv::reports)
foreach(folder bounds clf verify reports cli)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
    target_link_libraries(${name} PRIVATE ${fbv_dep_${folder}} PkgConfig::FBV_MPFR
                                          GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE
      FBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      FBV_BINARY_DIR="${PROJECT_BINARY_DIR}")
    set(labels "")
    if(name MATCHES "_slow_")
      set(labels slow)
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "${labels}")
  endforeach()
endforeach()

# The repository is self-contained: nothing it tracks refers to the steering folder beside it
# (docs/theory.md and tests/data/ are its own copies).
add_test(NAME RepositoryIsSelfContained
         COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${PROJECT_SOURCE_DIR} -P
                 ${PROJECT_SOURCE_DIR}/cmake/check_self_contained.cmake)

# The dependency direction of README.md "Layout": no folder includes a later folder's headers.
add_test(NAME LayeringHolds
         COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${PROJECT_SOURCE_DIR} -P
                 ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
