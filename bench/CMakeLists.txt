# Benchmarks (Google Benchmark), each beside its peer from SLICOT measured in the same run.
# Every bench_*.cpp here becomes build/bin/bench_<name>.
find_package(benchmark REQUIRED)
find_library(SLICOT_LIBRARY NAMES slicot REQUIRED)
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE maglev::experiments benchmark::benchmark
                        ${SLICOT_LIBRARY} LAPACK::LAPACK gfortran maglev_warnings)
endforeach()
