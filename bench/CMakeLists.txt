# Benchmarks print figures; they are never run as tests. `cmake --build build
# --target bench` builds and runs them.
set(_benches bench_plant bench_closed_loop bench_pce bench_ensemble bench_sparse
             bench_study_file)
foreach(b IN LISTS _benches)
  add_executable(${b} EXCLUDE_FROM_ALL ${b}.c)
  target_link_libraries(${b} PRIVATE mavuq_flags mavuq ${MATH_LIBRARY})
endforeach()
target_link_libraries(bench_study_file PRIVATE PkgConfig::ZLIB) # a channel's deflated size
# The MPI speed-up, when MPI is built (Open MPI refuses to run as root
# unless told so, as the MPI test does).
set(_mpi_bench)
if(MAVUQ_MPI)
  set(_mpi_bench COMMAND ${CMAKE_COMMAND} -E env OMPI_ALLOW_RUN_AS_ROOT=1
                 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 $<TARGET_FILE:mavuq_shell>
                 ${CMAKE_CURRENT_SOURCE_DIR}/mpi_speedup.lua ${MPIEXEC_EXECUTABLE})
endif()
add_custom_target(bench COMMAND bench_plant COMMAND bench_closed_loop COMMAND bench_pce
                  COMMAND bench_ensemble COMMAND bench_sparse COMMAND bench_study_file
                  COMMAND mavuq_shell ${CMAKE_CURRENT_SOURCE_DIR}/sparse_accuracy.lua
                  COMMAND mavuq_shell ${CMAKE_CURRENT_SOURCE_DIR}/quantile_band.lua
                  COMMAND mavuq_shell ${CMAKE_CURRENT_SOURCE_DIR}/pick_freeze.lua
                  COMMAND mavuq_shell ${CMAKE_CURRENT_SOURCE_DIR}/streaming.lua
                  COMMAND mavuq_shell ${CMAKE_CURRENT_SOURCE_DIR}/nominal_runs.lua
                  ${_mpi_bench}
                  DEPENDS ${_benches} mavuq_shell USES_TERMINAL)
