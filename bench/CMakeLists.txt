# Benchmarks (Google Benchmark): one program per .cpp in this folder, never run as tests.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE grainbridge_app benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE GRAINBRIDGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             GRAINBRIDGE_BENCH_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  grainbridge_warnings(${name})
endforeach()
