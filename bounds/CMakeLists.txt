# fbv_bounds: interval scalar, autodiff, Problem interface, branch and bound, quantities, Table 1.
# Every .cc of bounds/ and its subfolders (engine, constructions, flow): a new construction is a new
# folder plus one line in bounds/constructions/registry.cc.
file(GLOB_RECURSE fbv_bounds_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(fbv_bounds ${fbv_bounds_sources} ${FBV_VERSION_CC})
add_dependencies(fbv_bounds fbv_version_gen)
add_library(fbv::bounds ALIAS fbv_bounds)
target_include_directories(fbv_bounds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fbv_bounds PUBLIC Eigen3::Eigen Boost::headers TBB::tbb Threads::Threads)
# Outward rounding must survive optimisation (toolchain.md section 4); no FMA contraction, so that
# results are the same on every x86-64 machine.
target_compile_options(fbv_bounds PUBLIC
  $<$<CXX_COMPILER_ID:GNU,Clang>:-frounding-math -ffp-contract=off>)
