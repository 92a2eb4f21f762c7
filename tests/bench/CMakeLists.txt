# Benchmarks: separate executables, never run by ctest. Each writes CSV.
file(GLOB GRANULAR_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src IN LISTS GRANULAR_BENCHES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/bench_common.hpp)
  # The engine's private headers too: dense_packing.hpp, finite_strain.hpp.
  target_link_libraries(${name} PRIVATE granular_engine granular_engine_internal)
endforeach()
