cmake_minimum_required(VERSION 3.18)
project(mavuq VERSION 0.1.0 DESCRIPTION "Uncertainty quantification of multirotor flight"
        LANGUAGES C)

include(GNUInstallDirs)
include(CTest)

option(MAVUQ_WERROR "Treat compiler warnings as errors" OFF)
option(MAVUQ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# ---- dependencies ---------------------------------------------------------
find_package(PkgConfig)
set(_debian_hint "on Debian: apt-get install")

if(PKG_CONFIG_FOUND)
  pkg_search_module(LUA IMPORTED_TARGET lua5.4 lua-5.4 lua54)
endif()
if(NOT LUA_FOUND)
  message(FATAL_ERROR "mavuq needs Lua 5.4 (headers and library); not found. "
                      "${_debian_hint} liblua5.4-dev pkg-config")
endif()

find_path(READLINE_INCLUDE_DIR readline/readline.h)
find_library(READLINE_LIBRARY readline)
if(NOT READLINE_INCLUDE_DIR OR NOT READLINE_LIBRARY)
  message(FATAL_ERROR "mavuq needs GNU readline; not found. ${_debian_hint} libreadline-dev")
endif()

if(PKG_CONFIG_FOUND)
  pkg_search_module(LAPACKE IMPORTED_TARGET lapacke)
endif()
if(NOT LAPACKE_FOUND)
  message(FATAL_ERROR "mavuq needs LAPACKE (the C interface of LAPACK); not found. "
                      "${_debian_hint} liblapacke-dev")
endif()
if(PKG_CONFIG_FOUND)
  pkg_search_module(HDF5 IMPORTED_TARGET hdf5 hdf5-serial)
endif()
if(NOT HDF5_FOUND)
  message(FATAL_ERROR "mavuq needs HDF5 (study files); not found. "
                      "${_debian_hint} libhdf5-dev")
endif()
# zlib: study files' chunks deflated on every core (HDF5's own filter is
# one thread), bytes HDF5's deflate filter reads.
if(PKG_CONFIG_FOUND)
  pkg_search_module(ZLIB IMPORTED_TARGET zlib)
endif()
if(NOT ZLIB_FOUND)
  message(FATAL_ERROR "mavuq needs zlib (study files); not found. ${_debian_hint} zlib1g-dev")
endif()
# MPI ensembles (mpirun -n N mavuq script.lua): on when Open MPI is found.
find_package(MPI COMPONENTS C QUIET)
option(MAVUQ_MPI "spread ensembles over the ranks of an MPI job" ${MPI_C_FOUND})
if(MAVUQ_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "MAVUQ_MPI is on but MPI was not found. "
                      "${_debian_hint} libopenmpi-dev openmpi-bin")
endif()
find_package(BLAS)
if(NOT BLAS_FOUND)
  message(FATAL_ERROR "mavuq needs a BLAS; not found. ${_debian_hint} libblas-dev")
endif()
find_library(MATH_LIBRARY m REQUIRED)
find_package(Threads REQUIRED)

# ---- flags shared by every target of the project ---------------------------
add_library(mavuq_flags INTERFACE)
target_compile_features(mavuq_flags INTERFACE c_std_11)
target_compile_definitions(mavuq_flags INTERFACE _POSIX_C_SOURCE=200809L)
target_compile_options(mavuq_flags INTERFACE -Wall -Wextra $<$<BOOL:${MAVUQ_WERROR}>:-Werror>)
# No fused multiply-add the source does not write: a batch of runs
# (plugins/plants/rotorcraft_batch.c, built for AVX2 and the baseline) then
# does each run's arithmetic exactly as the run alone does.
target_compile_options(mavuq_flags INTERFACE -ffp-contract=off)
# The batched loops take square roots of lanes that cannot be negative:
# without errno to set, the compiler computes them as one vector.
set_source_files_properties(core/attitude.c plugins/plants/rotorcraft_batch.c PROPERTIES
                            COMPILE_OPTIONS -fno-math-errno)
if(MAVUQ_SANITIZE)
  # -O1 (after the build type's own -O): the sanitizers' checks stay, and the
  # suite runs two to three times faster than at -O0, as AddressSanitizer's
  # documentation recommends for usable speed. -g1 (after the build type's
  # -g): the line tables the reports' stacks need, built faster.
  set(_san -O1 -g1 -fsanitize=address,undefined -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
  target_compile_options(mavuq_flags INTERFACE ${_san})
  target_link_options(mavuq_flags INTERFACE ${_san})
endif()
set(CMAKE_C_EXTENSIONS OFF)

# ---- the core library, with the built-in components ------------------------
set(MAVUQ_BUILTIN_PLUGINS
    plants/quadrotor
    plants/hexarotor
    plants/octorotor
    controllers/openloop
    controllers/mpc
    controllers/pid
    disturbances/sine_gust
    disturbances/wind
    disturbances/one_cosine
    disturbances/dryden
    sensors/noisy
    sensors/kalman
    sensors/complementary
    surrogates/pce_regression
    surrogates/pce_projection
    surrogates/lars
    surrogates/omp
    surrogates/ols
    surrogates/auto
    surrogates/kriging)

# A plugin's other source files, beside plugins/<name>.c, and those that
# several built-in plugins share.
set(MAVUQ_PLUGIN_EXTRA_auto plugins/surrogates/auto_surrogate.c plugins/surrogates/auto_sets.c
    plugins/surrogates/auto_cv.c plugins/surrogates/auto_group.c plugins/surrogates/auto_save.c)
set(MAVUQ_PLUGIN_EXTRA_dryden plugins/disturbances/dryden_kl.c
    plugins/disturbances/dryden_sines.c plugins/disturbances/dryden_noise.c)
set(MAVUQ_PLUGIN_EXTRA_kriging plugins/surrogates/kriging_surrogate.c
    plugins/surrogates/kriging_trend.c plugins/surrogates/kriging_modes.c
    plugins/surrogates/kriging_fit.c plugins/surrogates/kriging_predict.c
    plugins/surrogates/kriging_moments.c plugins/surrogates/kriging_save.c
    plugins/surrogates/kriging_gp.c)
set(MAVUQ_BUILTIN_SHARED plugins/surrogates/pce.c plugins/surrogates/sparse_pce.c
    plugins/surrogates/sparse_surrogate.c plugins/surrogates/sparse_target.c
    plugins/surrogates/sparse_groups.c plugins/surrogates/sparse_save.c
    plugins/sensors/measurement.c plugins/plants/rotorcraft.c plugins/plants/rotorcraft_batch.c)

set(MQ_BUILTIN_DECLS "")
set(MQ_BUILTIN_ENTRIES "")
set(_builtin_sources "")
foreach(p IN LISTS MAVUQ_BUILTIN_PLUGINS)
  get_filename_component(_name ${p} NAME)
  string(APPEND MQ_BUILTIN_DECLS "const mq_component *mq_builtin_${_name}(void);\n")
  string(APPEND MQ_BUILTIN_ENTRIES "    mq_builtin_${_name},\n")
  list(APPEND _builtin_sources plugins/${p}.c ${MAVUQ_PLUGIN_EXTRA_${_name}})
endforeach()
configure_file(core/builtins.c.in ${CMAKE_CURRENT_BINARY_DIR}/builtins.c @ONLY)

# The built-in components are compiled as a plugin is, with the public
# include directory only: <mavuq/plugin.h> is all they can see.
add_library(mavuq_builtins OBJECT ${_builtin_sources} ${MAVUQ_BUILTIN_SHARED})
target_include_directories(mavuq_builtins PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_compile_definitions(mavuq_builtins PRIVATE MQ_BUILTIN)
target_link_libraries(mavuq_builtins PRIVATE mavuq_flags)
set_target_properties(mavuq_builtins PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                C_VISIBILITY_PRESET hidden)

# libmavuq exports what its public headers declare with MQ_API, nothing else.
add_library(mavuq SHARED
  core/error.c core/digest.c core/name.c core/suggest.c core/atomic_file.c core/params.c core/registry.c core/host.c
  core/instance.c core/rk4.c core/sim.c core/sim_batch.c core/run.c core/metrics.c core/csv.c core/mission.c core/min_snap.c
  core/qp.c core/qp_batch.c core/eigen.c core/mixer.c core/rotors.c core/allocation.c core/attitude.c core/thrust_limits.c
  core/thrust_adapter.c core/random.c core/normal.c core/root.c core/incomplete.c core/truncnormal.c core/counter_rng.c core/gauss_rules.c core/family.c core/copula.c core/design.c core/quadrature.c core/sobol_directions.c core/basis.c
  core/pce.c core/sparse.c core/rounding.c core/stats.c core/moments.c core/calibrate.c core/space.c core/space_builder.c core/engine.c core/checkpoint.c core/scenario_model.c core/function_model.c core/study.c core/surrogate.c core/surrogate_instance.c core/surrogate_checks.c core/surrogate_departures.c core/surrogate_refits.c core/result.c core/probability.c core/learning.c core/refine.c core/explore.c core/local_error.c core/quantile_interval.c core/pick_freeze.c core/bootstrap.c core/distributions.c
  core/ensemble.c core/blas_threads.c core/study_save.c core/study_load.c core/study_meaning.c core/h5_checked.c core/h5_chunks.c core/cluster.c
  core/parallel.c core/expansion.c
  core/morris.c core/shapley.c
  core/limit_state.c core/form.c core/subset.c core/reliability.c
  core/density.c core/mcmc.c core/mcmc_ensemble.c core/mcmc_metropolis.c core/mcmc_diagnostics.c core/mcmc_batch.c core/bayes.c core/joint.c
  $<TARGET_OBJECTS:mavuq_builtins>
  ${CMAKE_CURRENT_BINARY_DIR}/builtins.c)
target_include_directories(mavuq
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/core/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE core)
target_link_libraries(mavuq PRIVATE mavuq_flags PkgConfig::LAPACKE PkgConfig::HDF5 PkgConfig::ZLIB
                      ${BLAS_LIBRARIES} ${MATH_LIBRARY} ${CMAKE_DL_LIBS} Threads::Threads)
if(MAVUQ_MPI)
  target_compile_definitions(mavuq PRIVATE MQ_WITH_MPI)
  target_link_libraries(mavuq PRIVATE MPI::MPI_C)
endif()
set_target_properties(mavuq PROPERTIES VERSION ${PROJECT_VERSION}
                                       SOVERSION ${PROJECT_VERSION_MAJOR}
                                       C_VISIBILITY_PRESET hidden)
# The public headers are C11: a program built with mavuq::mavuq is too.
target_compile_features(mavuq INTERFACE c_std_11)

# ---- the Lua binding and the mavuq program ---------------------------------
set(MAVUQ_LUA_SOURCES lua/lmavuq.c lua/lutil.c lua/loptions.c lua/linterrupt.c lua/lcsv.c lua/lcomponents.c lua/lmodel.c lua/lrun.c
  lua/lscenario.c lua/lrandom.c lua/lresult.c lua/lquery.c lua/lstatistics.c lua/lsurrogate.c lua/lexport.c lua/lfit.c lua/lensemble.c lua/lresume.c lua/lreserved.c lua/lsource.c lua/lfunction.c lua/lsobol.c lua/ldata.c lua/lenrich.c lua/lspace.c lua/lcopula.c lua/lstudy.c lua/lshard.c lua/lhelp.c lua/lplugins.c
  lua/ldefine.c lua/lcopy.c lua/lworkers.c lua/lprogress.c lua/lcontroller.c lua/lcalibrate.c lua/lcalibrate_parameters.c lua/lcalibration.c lua/lplot.c
  lua/lplotfigure.c lua/lgnuplot.c lua/lplottunnel.c lua/lplotseries.c lua/lplotdensity.c
  lua/lscreening.c lua/lmorris.c lua/lshapley.c
  lua/lreliability.c
  lua/ltargets.c lua/lbayes.c lua/lposterior.c lua/lsamples.c lua/lplotposterior.c)
set(MAVUQ_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/mavuq/plugins)
set_source_files_properties(lua/lplugins.c PROPERTIES COMPILE_DEFINITIONS
  MAVUQ_PLUGIN_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/mavuq/plugins")
# Compiled once for the shell and the module below: position independent,
# and hidden but for the module's entry (luaopen_mavuq).
add_library(mavuq_lua OBJECT ${MAVUQ_LUA_SOURCES})
target_link_libraries(mavuq_lua PUBLIC mavuq_flags mavuq PkgConfig::LUA)
set_target_properties(mavuq_lua PROPERTIES POSITION_INDEPENDENT_CODE ON
                                           C_VISIBILITY_PRESET hidden)

add_executable(mavuq_shell lua/main.c lua/docall.c lua/repl.c lua/input.c lua/complete.c
  lua/pretty.c)
target_include_directories(mavuq_shell PRIVATE lua ${READLINE_INCLUDE_DIR})
target_link_libraries(mavuq_shell PRIVATE mavuq_flags mavuq_lua mavuq PkgConfig::LUA
                      ${READLINE_LIBRARY} ${MATH_LIBRARY})
set_target_properties(mavuq_shell PROPERTIES OUTPUT_NAME mavuq
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# The same binding as a module for the stock interpreter (`require "mavuq"`):
# it takes the Lua API from the interpreter, so it does not link liblua.
set(MAVUQ_LUA_CMOD_DIR ${CMAKE_INSTALL_LIBDIR}/lua/5.4)
add_library(mavuq_lua_module MODULE $<TARGET_OBJECTS:mavuq_lua>)
target_link_libraries(mavuq_lua_module PRIVATE mavuq_flags mavuq)
set_target_properties(mavuq_lua_module PROPERTIES OUTPUT_NAME mavuq PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/lua
  INSTALL_RPATH "$ORIGIN/../.." C_VISIBILITY_PRESET hidden)

# ---- install ---------------------------------------------------------------
install(TARGETS mavuq EXPORT mavuqTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS mavuq_shell RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS mavuq_lua_module LIBRARY DESTINATION ${MAVUQ_LUA_CMOD_DIR})
install(DIRECTORY DESTINATION ${MAVUQ_PLUGIN_DIR})
install(DIRECTORY core/include/mavuq DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES man/mavuq.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES man/mavuq.7 DESTINATION ${CMAKE_INSTALL_MANDIR}/man7)
install(FILES man/mavuq.3 man/mavuq-plugin.3 DESTINATION ${CMAKE_INSTALL_MANDIR}/man3)
# The pkg-config file for plugin authors (mavuq-plugin(3)). Its prefix is
# ${pcfiledir} and the way back up from the pkgconfig directory, so the
# installed file stays right under whatever `cmake --install --prefix` says.
set(MAVUQ_PC_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(IS_ABSOLUTE "${MAVUQ_PC_DIR}")
  set(MAVUQ_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH _pc_up "/${MAVUQ_PC_DIR}" "/")
  string(REGEX REPLACE "/$" "" _pc_up "${_pc_up}")
  set(MAVUQ_PC_PREFIX "\${pcfiledir}/${_pc_up}")
endif()
foreach(_d LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${_d}}")
    set(MAVUQ_PC_${_d} "${CMAKE_INSTALL_${_d}}")
  else()
    set(MAVUQ_PC_${_d} "\${prefix}/${CMAKE_INSTALL_${_d}}")
  endif()
endforeach()
configure_file(mavuq-plugin.pc.in ${CMAKE_CURRENT_BINARY_DIR}/mavuq-plugin.pc @ONLY)
# The pkg-config file of libmavuq for C programs. libmavuq is a shared
# library that names its own dependencies: a program links -lmavuq alone;
# Libs.private lists what libmavuq links, for a `pkg-config --static` query.
set(_pc_private ${LAPACKE_LDFLAGS} ${BLAS_LIBRARIES} ${HDF5_LDFLAGS} ${ZLIB_LDFLAGS} -lm
                 ${CMAKE_THREAD_LIBS_INIT})
foreach(_lib IN LISTS CMAKE_DL_LIBS)
  list(APPEND _pc_private -l${_lib})
endforeach()
if(MAVUQ_MPI)
  list(APPEND _pc_private ${MPI_C_LIBRARIES})
endif()
list(REMOVE_DUPLICATES _pc_private)
list(JOIN _pc_private " " MAVUQ_PC_LIBS_PRIVATE)
configure_file(mavuq.pc.in ${CMAKE_CURRENT_BINARY_DIR}/mavuq.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mavuq-plugin.pc ${CMAKE_CURRENT_BINARY_DIR}/mavuq.pc
        DESTINATION ${MAVUQ_PC_DIR})
# The CMake package: find_package(mavuq) gives the imported target
# mavuq::mavuq (the headers and libmavuq), relocated with the prefix.
include(CMakePackageConfigHelpers)
set(MAVUQ_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mavuq)
install(EXPORT mavuqTargets NAMESPACE mavuq:: DESTINATION ${MAVUQ_CMAKE_DIR})
configure_package_config_file(mavuqConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mavuqConfig.cmake INSTALL_DESTINATION ${MAVUQ_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mavuqConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mavuqConfig.cmake
        ${CMAKE_CURRENT_BINARY_DIR}/mavuqConfigVersion.cmake DESTINATION ${MAVUQ_CMAKE_DIR})
# The example plugins, for users to copy and build (mavuq-plugin(3)); the
# script that tests them needs the build tree and stays behind.
install(DIRECTORY plugins/examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples
        PATTERN test_out_of_tree.sh EXCLUDE)
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mavuq/scenarios)

# ---- tests and benchmarks --------------------------------------------------
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
