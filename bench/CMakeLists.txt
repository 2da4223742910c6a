# Benchmarks (Google Benchmark): timing only, never a gate. One executable per bench/*_bench.cc.
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${benches})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE fbv::reports benchmark::benchmark benchmark::benchmark_main)
endforeach()
