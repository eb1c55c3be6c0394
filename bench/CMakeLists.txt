# Benchmarks print figures; they are never run as tests. `cmake --build build
# --target bench` builds and runs them.
add_executable(bench_plant EXCLUDE_FROM_ALL bench_plant.c)
target_include_directories(bench_plant PRIVATE ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(bench_plant PRIVATE mavuq_flags mavuq ${MATH_LIBRARY})
add_custom_target(bench COMMAND bench_plant DEPENDS bench_plant USES_TERMINAL)
