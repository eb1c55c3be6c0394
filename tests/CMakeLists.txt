# C unit tests, test plugins and Lua-level tests, all run by ctest.

# Test plugins: a good one, ones built for another major ABI (and the old
# layout of ABI 4), one claiming a newer minor, one without an entry, one
# whose entry is data, one with a short ops table, a controller that fails
# on purpose, one that takes a name of the API, a surrogate with an option
# named as a fit's own key (clash), and a disturbance and a
# surrogate method that misbehave (NaN answers, failures without a message),
# and a thrust controller with a preset value of no numbers.
foreach(p push wrong_abi old_abi newer_minor no_entry entry_data short_ops faulty shadow
    wild_gust wild_fit null_preset clash)
  add_library(test_plugin_${p} MODULE plugins/${p}.c)
  target_include_directories(test_plugin_${p} PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
  target_link_libraries(test_plugin_${p} PRIVATE mavuq_flags)
endforeach()
# The newer minor's plugin claiming minor -1 instead.
add_library(test_plugin_negative_minor MODULE plugins/newer_minor.c)
target_include_directories(test_plugin_negative_minor PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
target_compile_definitions(test_plugin_negative_minor PRIVATE CLAIMED_MINOR=-1)
target_link_libraries(test_plugin_negative_minor PRIVATE mavuq_flags)
# A plugin built against the frozen header of ABI 5.0: a later minor must
# load it.
add_library(test_plugin_abi50 MODULE plugins/abi50.c)
target_include_directories(test_plugin_abi50 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/abi/5.0)
target_link_libraries(test_plugin_abi50 PRIVATE mavuq_flags)
# A plant built against the frozen header of ABI 5.10, whose vehicle
# description ends before the rotors: a later minor fills them in.
add_library(test_plugin_plant510 MODULE plugins/plant510.c)
target_include_directories(test_plugin_plant510 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/abi/5.10)
target_link_libraries(test_plugin_plant510 PRIVATE mavuq_flags)
# The example surrogate of plugins/examples, built here for the C test, and
# against the frozen header of each earlier minor with surrogates (5.1 to
# 5.12): a later minor must load them all.
add_library(test_plugin_quadratic MODULE ${PROJECT_SOURCE_DIR}/plugins/examples/quadratic.c)
target_include_directories(test_plugin_quadratic PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
target_link_libraries(test_plugin_quadratic PRIVATE mavuq_flags ${MATH_LIBRARY})
foreach(minor 1 2 3 4 5 6 7 8 9 10 11 12)
  add_library(test_plugin_quadratic5${minor} MODULE ${PROJECT_SOURCE_DIR}/plugins/examples/quadratic.c)
  target_include_directories(test_plugin_quadratic5${minor} PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/abi/5.${minor})
  target_link_libraries(test_plugin_quadratic5${minor} PRIVATE mavuq_flags ${MATH_LIBRARY})
endforeach()

function(mavuq_c_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE mavuq_flags mavuq Threads::Threads ${MATH_LIBRARY})
  add_test(NAME ${name} COMMAND ${name})
  if(MAVUQ_SANITIZE) # a test may check the same on less data there
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "MAVUQ_SANITIZED=1")
  endif()
endfunction()

mavuq_c_test(test_plant)
mavuq_c_test(test_params)
mavuq_c_test(test_qp)
# The MPC's batch against its lanes alone: the plugin's source built as a
# module, so that the test holds the thrust-vector component itself.
add_library(test_plugin_mpc MODULE ${PROJECT_SOURCE_DIR}/plugins/controllers/mpc.c)
target_include_directories(test_plugin_mpc PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
target_link_libraries(test_plugin_mpc PRIVATE mavuq_flags ${MATH_LIBRARY})
mavuq_c_test(test_mpc_batch)
target_compile_definitions(test_mpc_batch PRIVATE MPC_PLUGIN="$<TARGET_FILE:test_plugin_mpc>")
mavuq_c_test(test_mission)
mavuq_c_test(test_min_snap)
mavuq_c_test(test_thrust)
mavuq_c_test(test_allocation)
# The multirotors' sin and cos, a plugin source's own function, built here
# with its source (it needs <mavuq/plugin.h> alone).
add_executable(test_sincos test_sincos.c ${PROJECT_SOURCE_DIR}/plugins/plants/rotorcraft.c)
target_include_directories(test_sincos PRIVATE ${PROJECT_SOURCE_DIR}/core/include
                           ${PROJECT_SOURCE_DIR}/plugins/plants)
target_link_libraries(test_sincos PRIVATE mavuq_flags ${MATH_LIBRARY})
add_test(NAME test_sincos COMMAND test_sincos)
mavuq_c_test(test_design)
mavuq_c_test(test_pce)
mavuq_c_test(test_ensemble)
mavuq_c_test(test_engine)
mavuq_c_test(test_loader)
mavuq_c_test(test_failures)
mavuq_c_test(test_disturbances)
mavuq_c_test(test_dryden)
mavuq_c_test(test_sensors)
# Batched runs bit for bit their runs alone: the plants' batched derivative
# and ensembles one sample at a time against batches.
mavuq_c_test(test_batch)
mavuq_c_test(test_eigen)
mavuq_c_test(test_surrogate)
target_link_libraries(test_surrogate PRIVATE ${CMAKE_DL_LIBS})
# One Gaussian process of the kriging plugin, its source built in; with
# `export DIR` it writes the data of the OpenTURNS comparison.
mavuq_c_test(test_kriging)
target_sources(test_kriging PRIVATE ${PROJECT_SOURCE_DIR}/plugins/surrogates/kriging_gp.c)
target_include_directories(test_kriging PRIVATE ${PROJECT_SOURCE_DIR}/plugins/surrogates)
mavuq_c_test(test_parallel)
mavuq_c_test(test_sparse)
target_link_libraries(test_sparse PRIVATE PkgConfig::LAPACKE) # dgels, the reference least squares
mavuq_c_test(test_writes)
mavuq_c_test(test_quantiles)
mavuq_c_test(test_families)
mavuq_c_test(test_transform)
mavuq_c_test(test_dist_tails)
mavuq_c_test(test_copula)
mavuq_c_test(test_space_builder)
mavuq_c_test(test_moments)
mavuq_c_test(test_study_file)
target_link_libraries(test_study_file PRIVATE PkgConfig::HDF5)
# Crafted study files, each refused naming the object or loaded as its
# base; HDF5's allocations on the error paths of damaged files are left
# out of the leak check, as for lua_study_damage below.
mavuq_c_test(test_study_corpus)
target_link_libraries(test_study_corpus PRIVATE PkgConfig::HDF5)
if(MAVUQ_SANITIZE)
  set_tests_properties(test_study_corpus PROPERTIES ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_hdf5.supp")
endif()
target_compile_definitions(test_surrogate PRIVATE
  QUADRATIC_PLUGIN="$<TARGET_FILE:test_plugin_quadratic>"
  QUADRATIC51_PLUGIN="$<TARGET_FILE:test_plugin_quadratic51>"
  QUADRATIC52_PLUGIN="$<TARGET_FILE:test_plugin_quadratic52>"
  QUADRATIC53_PLUGIN="$<TARGET_FILE:test_plugin_quadratic53>"
  QUADRATIC54_PLUGIN="$<TARGET_FILE:test_plugin_quadratic54>"
  QUADRATIC55_PLUGIN="$<TARGET_FILE:test_plugin_quadratic55>"
  QUADRATIC56_PLUGIN="$<TARGET_FILE:test_plugin_quadratic56>"
  QUADRATIC57_PLUGIN="$<TARGET_FILE:test_plugin_quadratic57>"
  QUADRATIC58_PLUGIN="$<TARGET_FILE:test_plugin_quadratic58>"
  QUADRATIC59_PLUGIN="$<TARGET_FILE:test_plugin_quadratic59>"
  QUADRATIC510_PLUGIN="$<TARGET_FILE:test_plugin_quadratic510>"
  QUADRATIC511_PLUGIN="$<TARGET_FILE:test_plugin_quadratic511>"
  QUADRATIC512_PLUGIN="$<TARGET_FILE:test_plugin_quadratic512>")
target_compile_definitions(test_failures PRIVATE
  FAULTY_PLUGIN="$<TARGET_FILE:test_plugin_faulty>")
target_compile_definitions(test_loader PRIVATE
  PUSH_PLUGIN="$<TARGET_FILE:test_plugin_push>"
  WRONG_ABI_PLUGIN="$<TARGET_FILE:test_plugin_wrong_abi>"
  OLD_ABI_PLUGIN="$<TARGET_FILE:test_plugin_old_abi>"
  NEWER_MINOR_PLUGIN="$<TARGET_FILE:test_plugin_newer_minor>"
  NEGATIVE_MINOR_PLUGIN="$<TARGET_FILE:test_plugin_negative_minor>"
  NULL_PRESET_PLUGIN="$<TARGET_FILE:test_plugin_null_preset>"
  ENTRY_DATA_PLUGIN="$<TARGET_FILE:test_plugin_entry_data>"
  SHADOW_PLUGIN="$<TARGET_FILE:test_plugin_shadow>"
  SHORT_OPS_PLUGIN="$<TARGET_FILE:test_plugin_short_ops>"
  ABI50_PLUGIN="$<TARGET_FILE:test_plugin_abi50>"
  PLANT510_PLUGIN="$<TARGET_FILE:test_plugin_plant510>"
  NO_ENTRY_PLUGIN="$<TARGET_FILE:test_plugin_no_entry>")

# Lua tests: each script asserts what it checks; mavuq exits non-zero on failure.
# MAVUQ_BLAS tells them whether the BLAS is OpenBLAS, whose threads they check.
set(_blas_kind other)
if(BLAS_LIBRARIES MATCHES "openblas")
  set(_blas_kind openblas)
endif()
set(_lua_dir ${CMAKE_CURRENT_SOURCE_DIR}/lua)
foreach(t openloop bad_input closed_loop uq_functions uq_scenario uq_bad_input lua_models plot
    robustness aero turbulence parametric surrogates lua_errors sparse nul_bytes hostile_plugins
    quantiles sensitivity surrogate_functions probability covering bootstrap density distributions copula study_file shards checkpoint moments controllers calibrate
    study_minors
    calibrate_status
    bad_input_corpus file_targets mission options fit_errors auto_method refine names_messages
    run_data rounding_constant kriging kriging_moments ak_mcs
    morris shapley reliability bayes bayes_closed_loop minimum_snap headings lua_threads sensors
    multirotors)
  add_test(NAME lua_${t} COMMAND mavuq_shell ${_lua_dir}/${t}.lua)
  set_tests_properties(lua_${t} PROPERTIES ENVIRONMENT
    "LUA_PATH=${_lua_dir}/?.lua;MAVUQ_PLUGIN_PATH=$<TARGET_FILE_DIR:test_plugin_push>;MAVUQ_TEST_PLUGINS=$<TARGET_FILE_DIR:test_plugin_push>;MAVUQ_BLAS=${_blas_kind}")
  if(MAVUQ_SANITIZE) # a test may check the same on less data there (fewer repetitions or runs)
    set_property(TEST lua_${t} APPEND PROPERTY ENVIRONMENT "MAVUQ_SANITIZED=1")
  endif()
endforeach()


# Fault injection on study files. HDF5 1.10 keeps memory on the error paths
# of damaged files: under the sanitizers its allocations are left out of
# the leak check (lsan_hdf5.supp), every memory error still stops the test.
# The bit flips over every kind of study file (fewer under the sanitizers,
# MAVUQ_SANITIZED; scripts/study_flips.sh runs many more). The suppressed
# allocations are told by the frame that called malloc, which the fast
# unwinder gives: the slow one made the test ten times slower.
add_test(NAME lua_study_damage COMMAND mavuq_shell ${_lua_dir}/study_damage.lua)
set(_damage_env "LUA_PATH=${_lua_dir}/?.lua")
if(MAVUQ_SANITIZE)
  list(APPEND _damage_env "MAVUQ_SANITIZED=1"
    "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1"
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_hdf5.supp")
endif()
set_tests_properties(lua_study_damage PROPERTIES ENVIRONMENT "${_damage_env}")

# MPI ensembles: the Lua test starts mpirun -n 2 itself (as root, which Open
# MPI refuses unless told so: CI runs as root).
if(MAVUQ_MPI)
  add_test(NAME lua_mpi COMMAND mavuq_shell ${_lua_dir}/mpi.lua ${MPIEXEC_EXECUTABLE})
  set(_mpi_env "LUA_PATH=${_lua_dir}/?.lua;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  if(MAVUQ_SANITIZE) # the ranks with full stacks, so that Open MPI's own allocations are told
    list(APPEND _mpi_env # apart (the test's own process, which starts no MPI, with fast ones)
      "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1"
      "MAVUQ_RANK_ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:fast_unwind_on_malloc=0"
      "MAVUQ_RANK_ASAN_QUICK_OPTIONS=detect_leaks=0:abort_on_error=1"
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_mpi.supp")
  endif()
  set_tests_properties(lua_mpi PROPERTIES ENVIRONMENT "${_mpi_env}")
endif()

# A gnuplot that fails: the error summarises it, the files are as they were.
add_test(NAME lua_plot_failure COMMAND mavuq_shell ${_lua_dir}/plot_failure.lua)
set_tests_properties(lua_plot_failure PROPERTIES ENVIRONMENT
  "LUA_PATH=${_lua_dir}/?.lua;PATH=${_lua_dir}/fixtures/fake_gnuplot:$ENV{PATH}")

# What a plot says and spans, read from the script the real gnuplot is
# given and the range it drew (fixtures/kept_gnuplot keeps both).
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plot_provenance)
add_test(NAME lua_plot_provenance COMMAND mavuq_shell ${_lua_dir}/plot_provenance.lua)
set_tests_properties(lua_plot_provenance PROPERTIES
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plot_provenance ENVIRONMENT
  "LUA_PATH=${_lua_dir}/?.lua;PATH=${_lua_dir}/fixtures/kept_gnuplot:$ENV{PATH}")

# The API fuzzer: 20 000 seeded random calls (under the sanitizers in the
# sanitize build), in a directory of their own for the files they write;
# its summary goes to stderr, what the calls print to stdout is dropped.
# scripts/fuzz.sh runs it longer, over many seeds.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fuzz_out)
# 20 000 calls; 10 000 under the sanitizers, where each costs about three
# times as much (scripts/fuzz.sh runs longer campaigns there).
set(_fuzz_calls 20000)
if(MAVUQ_SANITIZE)
  set(_fuzz_calls 10000)
endif()
add_test(NAME lua_fuzz COMMAND sh -c "\"$0\" \"$1\" 1 ${_fuzz_calls} >/dev/null"
  $<TARGET_FILE:mavuq_shell> ${_lua_dir}/fuzz.lua)
set_tests_properties(lua_fuzz PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fuzz_out)

# Ctrl-C keeps what was done: children of mavuq interrupt themselves.
add_test(NAME lua_interrupt COMMAND mavuq_shell ${_lua_dir}/interrupt.lua
  $<TARGET_FILE:mavuq_shell>)

# lua_errors.lua nests a run in a Lua model's call, then collects: freed
# memory is filled in, so that a use after free crashes the sanitizer build
# (the options of scripts/test.sh kept).
set_property(TEST lua_lua_errors APPEND PROPERTY ENVIRONMENT
  "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:max_free_fill_size=100000:free_fill_byte=190")

# The same Lua test under the stock interpreter, through `require "mavuq"`
# (not under the sanitizers: their runtime must be loaded first).
find_program(LUA_INTERPRETER NAMES lua5.4 lua)
if(LUA_INTERPRETER AND NOT MAVUQ_SANITIZE)
  add_test(NAME lua_stock_interpreter COMMAND ${LUA_INTERPRETER} -e
    "package.cpath = '$<TARGET_FILE_DIR:mavuq_lua_module>/?.so;' .. package.cpath; uq = require 'mavuq'"
    ${_lua_dir}/openloop.lua)
  set_tests_properties(lua_stock_interpreter PROPERTIES ENVIRONMENT "LUA_PATH=${_lua_dir}/?.lua")
  # errors of Lua models and the BLAS's threads, through require "mavuq"
  add_test(NAME lua_stock_interpreter_errors COMMAND ${LUA_INTERPRETER} -e
    "package.cpath = '$<TARGET_FILE_DIR:mavuq_lua_module>/?.so;' .. package.cpath; uq = require 'mavuq'"
    ${_lua_dir}/lua_errors.lua)
  set_tests_properties(lua_stock_interpreter_errors PROPERTIES ENVIRONMENT
    "LUA_PATH=${_lua_dir}/?.lua;MAVUQ_BLAS=${_blas_kind}")
endif()

# A failing script exits non-zero with file:line: and the field at fault.
add_test(NAME script_error_exit COMMAND ${CMAKE_COMMAND}
  -DPROGRAM=$<TARGET_FILE:mavuq_shell> -DARGS=${_lua_dir}/fixtures/bad_scenario.lua
  -DSTATUS=nonzero "-DSTDERR=bad_scenario.lua:4: quadrotor: inertia: expected a table of 3"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake)
# The shell survives bad input: errors are reported and later lines still run.
add_test(NAME repl_survives_bad_input COMMAND ${CMAKE_COMMAND}
  -DPROGRAM=$<TARGET_FILE:mavuq_shell> -DARGS=-i -DINPUT=${_lua_dir}/fixtures/repl_session.txt
  -DSTATUS=zero "-DSTDOUT=still here\t0.5\t101"
  "-DSTDERR=mass: expected a number in .*duration: expected a number in"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake)

# help() has a line for the plots, the result methods and uq.pce's options.
add_test(NAME help_functions COMMAND ${CMAKE_COMMAND}
  -DPROGRAM=$<TARGET_FILE:mavuq_shell> -DARGS=${_lua_dir}/fixtures/help_session.lua
  -DSTATUS=zero
  "-DSTDOUT=uq.plot.tunnel[{] result=, output=, sigmas=.*uq.plot.histogram[{].*uq.disturbance.define[{].*r:refit[{] method=.*r:enrich[{] samples = n [}].*uq.pce[(]f, inputs, [{] method=, <its options>, samples=.*montecarlo, 4 samples"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake)

# The examples of mavuq(7) run and print what the page says (the plots among
# them need gnuplot, which the set-up installs).
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/man_examples)
add_test(NAME man_examples COMMAND mavuq_shell ${_lua_dir}/man_examples.lua
  ${PROJECT_SOURCE_DIR}/man/mavuq.7)
set_tests_properties(man_examples PROPERTIES
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/man_examples)

# libmavuq exports exactly its public API; the Lua module, luaopen_mavuq.
add_test(NAME exports COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/exports.sh $<TARGET_FILE:mavuq>
  ${PROJECT_SOURCE_DIR}/core/include/mavuq $<TARGET_FILE:mavuq_lua_module>)
# Each public header compiles alone (C11, every warning an error).
add_test(NAME headers_alone COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/headers_alone.sh
  ${CMAKE_C_COMPILER} ${PROJECT_SOURCE_DIR}/core/include)
# The include graph and the call graph: no circle of includes in lua/ nor of
# calls between the files of core/ and of lua/ (read from the objects of
# libmavuq, the Lua binding and the shell), no long file in lua/, no
# core-private header outside core/.
add_test(NAME layering COMMAND mavuq_shell ${CMAKE_CURRENT_SOURCE_DIR}/layering.lua
  ${PROJECT_SOURCE_DIR} $<TARGET_OBJECTS:mavuq> $<TARGET_OBJECTS:mavuq_lua>
  $<TARGET_OBJECTS:mavuq_shell> COMMAND_EXPAND_LISTS)

# The sessions the README shows print what it says. In the release build
# only: they check the documentation, and their scenarios run under the
# sanitizers as the scenario tests (their quick modes) and the Lua tests;
# under them this replay alone took 190 s.
if(NOT MAVUQ_SANITIZE)
  add_test(NAME readme_transcripts COMMAND mavuq_shell ${_lua_dir}/readme_transcripts.lua
    ${PROJECT_SOURCE_DIR}/README.md $<TARGET_FILE:mavuq_shell> ${PROJECT_BINARY_DIR})
endif()

# The README's fresh-clone transcript is what the main job prints: the
# scenarios scripts/run.sh runs, run as it runs them (release build only, as
# the transcripts above).
if(NOT MAVUQ_SANITIZE)
  add_test(NAME readme_fresh_clone COMMAND mavuq_shell ${_lua_dir}/readme_fresh_clone.lua
    ${PROJECT_SOURCE_DIR}/README.md $<TARGET_FILE:mavuq_shell> ${PROJECT_BINARY_DIR}
    ${PROJECT_SOURCE_DIR})
endif()

# The plugin ABI version mavuq-plugin(3), mavuq(7) and the README state is
# that of <mavuq/plugin.h>.
add_test(NAME abi_documented COMMAND mavuq_shell ${_lua_dir}/abi_documented.lua
  ${PROJECT_SOURCE_DIR})

# The listings of the man pages are the files they name.
add_test(NAME man_listings COMMAND mavuq_shell ${_lua_dir}/man_listings.lua ${PROJECT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/man/mavuq-plugin.3)

# Every man page renders without a warning of groff -ww, with no request
# shown as text and no word run into the punctuation of an alternating-font
# macro before it.
find_program(GROFF groff)
file(GLOB _man_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/man/*.[1-9])
if(GROFF)
  add_test(NAME man_pages_lint COMMAND mavuq_shell ${_lua_dir}/man_lint.lua ${GROFF} ${_man_pages})
endif()

# The scenarios shipped with mavuq run to the end and write what they say.
add_test(NAME scenario_table2_nominal COMMAND ${CMAKE_COMMAND}
  -DPROGRAM=$<TARGET_FILE:mavuq_shell>
  "-DARGS=${PROJECT_SOURCE_DIR}/scenarios/table2_nominal.lua;${CMAKE_CURRENT_BINARY_DIR}/table2_nominal.csv"
  -DSTATUS=zero "-DSTDOUT=2.0     30   mavuq.*table written to"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake)
add_test(NAME scenario_seed_mission COMMAND ${CMAKE_COMMAND}
  -DPROGRAM=$<TARGET_FILE:mavuq_shell>
  "-DARGS=${PROJECT_SOURCE_DIR}/scenarios/seed_mission.lua;1;30;${CMAKE_CURRENT_BINARY_DIR}/seed_mission.csv"
  -DSTATUS=zero "-DSTDOUT=run completed.*RMSE\\(r_x\\).*trajectory written to"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake)
add_test(NAME scenario_first_flight COMMAND ${CMAKE_COMMAND}
  -DPROGRAM=$<TARGET_FILE:mavuq_shell> -DARGS=${PROJECT_SOURCE_DIR}/scenarios/first_flight.lua
  -DSTATUS=zero "-DSTDOUT=run completed.*3.00 "
  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake)

# The kriging plugin's Gaussian process against OpenTURNS (Debian's
# python3-openturns, run by the system's /usr/bin/python3) on three data
# sets: kriging_closed_loop_export.lua flies the seed's scenario for its
# RMSE(r_x) at 120 + 1000 runs, test_kriging exports that, Ishigami from
# 100 runs and borehole from 200 with its predictions and likelihoods, the
# script fits the same with OpenTURNS' KrigingAlgorithm and compares.
add_test(NAME kriging_openturns
  COMMAND sh -c "mkdir -p \"$2\" && \"$3\" \"$4\" \"$5\" \"$2\" && \"$1\" export \"$2\" && /usr/bin/python3 \"$6\" \"$2\""
          sh $<TARGET_FILE:test_kriging> ${CMAKE_CURRENT_BINARY_DIR}/kriging_openturns
          $<TARGET_FILE:mavuq_shell> ${_lua_dir}/kriging_closed_loop_export.lua
          ${PROJECT_SOURCE_DIR}/scenarios ${CMAKE_CURRENT_SOURCE_DIR}/kriging_openturns.py)
if(MAVUQ_SANITIZE)
  set_tests_properties(kriging_openturns PROPERTIES ENVIRONMENT "MAVUQ_SANITIZED=1")
endif()

# The interactive shell through a pseudo-terminal (tmux): multi-line input,
# pretty printing, TAB completion, Ctrl-C during an ensemble, history file.
add_test(NAME repl_pty COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/repl_pty.sh $<TARGET_FILE:mavuq_shell>)

# The example plugin as a user builds it: mavuq installed into a temporary
# prefix, plugins/examples built there with its Makefile and pkg-config, and
# loaded by the installed mavuq, whose open-loop hover under the plugin's
# constant force must give r(t) - r(0) = F/m t^2/2.
find_program(MAVUQ_MAKE NAMES make gmake)
if(MAVUQ_MAKE AND PKG_CONFIG_FOUND)
  add_test(NAME plugin_example_out_of_tree
    COMMAND sh ${PROJECT_SOURCE_DIR}/plugins/examples/test_out_of_tree.sh
            ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_INSTALL_LIBDIR} ${CMAKE_COMMAND})
  # a sanitized module cannot be loaded by the stock interpreter (the
  # sanitizers' runtime must come first): that step is skipped then
  set_tests_properties(plugin_example_out_of_tree PROPERTIES
    ENVIRONMENT "MAKE=${MAVUQ_MAKE};PKG_CONFIG=${PKG_CONFIG_EXECUTABLE};MAVUQ_SANITIZED=$<BOOL:${MAVUQ_SANITIZE}>")
endif()

# The kriging plugin's sources built by a third party against the installed
# prefix through pkg-config, loaded by path and fitted.
if(PKG_CONFIG_FOUND)
  add_test(NAME plugin_kriging_out_of_tree
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/kriging_out_of_tree.sh
            ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_INSTALL_LIBDIR} ${CMAKE_COMMAND})
  set_tests_properties(plugin_kriging_out_of_tree PROPERTIES
    ENVIRONMENT "PKG_CONFIG=${PKG_CONFIG_EXECUTABLE};CC=${CMAKE_C_COMPILER}")
endif()

# libmavuq as a C program's library: mavuq installed into a temporary
# prefix, tests/install/app.c built there through pkg-config and through
# find_package(mavuq), each checking the registry's built-in components
# and closed-form moments through the public API. Under the sanitizers the
# app is built with their flags too (their runtime must be loaded first).
set(_builtin_names "")
foreach(p IN LISTS MAVUQ_BUILTIN_PLUGINS)
  get_filename_component(_name ${p} NAME)
  list(APPEND _builtin_names ${_name})
endforeach()
add_test(NAME c_library_installed
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_INSTALL_LIBDIR}
          ${CMAKE_INSTALL_DOCDIR} ${CMAKE_COMMAND} ${CMAKE_GENERATOR} ${CMAKE_C_COMPILER}
          ${_builtin_names})
list(JOIN _san " " _app_cflags)
set_tests_properties(c_library_installed PROPERTIES
  ENVIRONMENT "PKG_CONFIG=${PKG_CONFIG_EXECUTABLE};APP_CFLAGS=${_app_cflags}")

# The seed's reproduction, each scenario in its quick mode: it checks its own
# consistency (PCE against MC, tunnels widening with v, Sobol bounds, its CSV
# and plot files) and fails when a check does.
foreach(sc paper_table2 paper_fig4 paper_cost sensitivity tutorial parametric effects turbulence
    seed_calibrated rotor_fault airframes)
  add_test(NAME scenario_${sc}_quick
    COMMAND mavuq_shell ${PROJECT_SOURCE_DIR}/scenarios/${sc}.lua quick
            out=${CMAKE_CURRENT_BINARY_DIR}/scenario_out)
endforeach()
# The paper's scenarios query only what their tables show and read the fit
# checks' cautions into their reports: a warning printed (a query of an
# output its fit flagged, or a warning at a fit) fails them.
set_tests_properties(scenario_paper_table2_quick scenario_paper_fig4_quick PROPERTIES
  FAIL_REGULAR_EXPRESSION "warning:")
if(MAVUQ_SANITIZE) # their quick checks on fewer Monte Carlo runs (scenarios/seed.lua)
  set_tests_properties(scenario_paper_table2_quick scenario_paper_fig4_quick
    scenario_effects_quick scenario_turbulence_quick PROPERTIES
    ENVIRONMENT "MAVUQ_SANITIZED=1")
endif()

# Screening and Shapley effects through the engine on C functions.
mavuq_c_test(test_morris)
mavuq_c_test(test_shapley)
# Reliability on the model itself: the C API on callbacks against closed
# forms; FORM and SORM against OpenTURNS (Debian's python3-openturns, run
# by the system's /usr/bin/python3) on the same problems and input laws;
# subset simulation and importance sampling by repetition.
mavuq_c_test(test_reliability)
add_test(NAME reliability_openturns
  COMMAND sh -c "mkdir -p \"$2\" && \"$1\" \"$3\" \"$2\" && /usr/bin/python3 \"$4\" \"$2\""
          sh $<TARGET_FILE:mavuq_shell> ${CMAKE_CURRENT_BINARY_DIR}/reliability_openturns
          ${_lua_dir}/reliability_export.lua ${CMAKE_CURRENT_SOURCE_DIR}/reliability_openturns.py)

# Study files read by h5py (Debian's python3-h5py, run by the system's
# /usr/bin/python3): study_h5py_export.lua saves studies and what mavuq
# says of them, the script reads the files as another program would.
add_test(NAME study_h5py
  COMMAND sh -c "mkdir -p \"$2\" && \"$1\" \"$3\" \"$2\" && /usr/bin/python3 \"$4\" \"$2\""
          sh $<TARGET_FILE:mavuq_shell> ${CMAKE_CURRENT_BINARY_DIR}/study_h5py
          ${_lua_dir}/study_h5py_export.lua ${CMAKE_CURRENT_SOURCE_DIR}/study_h5py.py)
set_tests_properties(study_h5py PROPERTIES ENVIRONMENT "LUA_PATH=${_lua_dir}/?.lua")

# Time limits. The seconds each test took on a quiet 2-core machine under
# ctest -j2 (release build, sanitizers); its TIMEOUT is six times its
# build's, and at least 60 s: a machine loaded by other work made tests up
# to 3.4 times slower, and a test grown slower than that fails here rather
# than under ctest's default of 1500 s. ctest -j2 also starts the longest
# first (COST), so that none runs alone at the end. Every other test takes
# under 4 s in either build. The sanitizers' seconds were measured at -O0;
# at -O1 (CMakeLists.txt) the suite takes about half as long, so they are
# upper bounds.
mavuq_c_test(test_mcmc)

set(_test_seconds
  # test                            release  sanitizers
  test_dist_tails                   9        68
  lua_mpi                           8        48
  scenario_paper_fig4_quick         5        44
  lua_uq_scenario                   12       44
  scenario_paper_table2_quick       6        37
  lua_fuzz                          8        30
  lua_sparse                        5        29
  scenario_seed_calibrated_quick    4        26
  lua_checkpoint                    17       22
  test_dryden                       6        18
  lua_bootstrap                     36       17
  lua_turbulence                    4        16
  lua_distributions                 10       16
  lua_covering                      45       16
  lua_quantiles                     6        28
  lua_refine                        2        15
  test_transform                    2        12
  man_examples                      5        20
  scenario_turbulence_quick         2        10
  scenario_effects_quick            2        10
  lua_study_damage                  19       16
  scenario_paper_cost_quick         2        9
  lua_shards                        3        9
  scenario_tutorial_quick           1        8
  lua_calibrate_status              2        8
  lua_sensitivity                   2        8
  lua_moments                       2        8
  lua_study_file                    2        7
  lua_plot                          2        6
  lua_fit_errors                    4        6
  lua_rounding_constant             1        4
  lua_interrupt                     2        6
  scenario_sensitivity_quick        1        5
  lua_copula                        3        5
  repl_pty                          4        4
  lua_surrogates                    1        4
  lua_kriging                       7        8
  lua_kriging_moments               4        8
  lua_ak_mcs                        15       60
  kriging_openturns                 12       25
  plugin_kriging_out_of_tree        2        2
  c_library_installed               3        3
  readme_transcripts                29       0
  readme_fresh_clone                15       0
  test_morris                       1        1
  test_shapley                      1        1
  lua_morris                        1        2
  lua_shapley                       1        2
  lua_reliability                   4        2
  reliability_openturns             1        3
  test_mcmc                         2        9
  lua_bayes                         5        27
  lua_bayes_closed_loop             12       23
  test_sensors                      3        10
  test_batch                        2        7
  lua_sensors                       1        1
  test_allocation                   1        1
  test_sincos                       1        2
  lua_multirotors                   1        3
  lua_headings                      1        2
  scenario_rotor_fault_quick        3        12
  scenario_airframes_quick          1        2)
get_property(_all_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${_all_tests} PROPERTIES TIMEOUT 60)
# Every test runs OpenBLAS on one thread: beside the test ctest -j2 runs on
# the other core, two BLAS threads spin for each other (lua_bootstrap's
# small least-squares refits took 50 s alone, 140 to 250 s in the suite,
# 29 s on one thread). test_surrogate sets two itself where it checks the
# fits' BLAS threads.
set_property(TEST ${_all_tests} APPEND PROPERTY ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
list(LENGTH _test_seconds _n)
math(EXPR _last "${_n} - 3")
foreach(i RANGE 0 ${_last} 3)
  list(GET _test_seconds ${i} _name)
  math(EXPR _column "${i} + 1")
  if(MAVUQ_SANITIZE)
    math(EXPR _column "${i} + 2")
  endif()
  list(GET _test_seconds ${_column} _seconds)
  math(EXPR _limit "6 * ${_seconds}")
  if(_limit LESS 60)
    set(_limit 60)
  endif()
  if(TEST ${_name})
    set_tests_properties(${_name} PROPERTIES TIMEOUT ${_limit} COST ${_seconds})
  endif()
endforeach()
