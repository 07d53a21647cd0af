# Benchmarks: programs, not tests. `make bench` builds and runs them; each
# prints its throughput figures. Every bench/bench_*.c is one program.
file(GLOB PMM_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${PMM_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PMM_PRIVATE_INCLUDE_DIRS})
  target_link_libraries(${name} PRIVATE pmm)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()
