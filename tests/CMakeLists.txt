# C unit tests, test plugins and Lua-level tests, all run by ctest.

# Test plugins: a good one, one built for another ABI, one without an entry.
foreach(p push wrong_abi no_entry)
  add_library(test_plugin_${p} MODULE plugins/${p}.c)
  target_include_directories(test_plugin_${p} PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
  target_link_libraries(test_plugin_${p} PRIVATE mavuq_flags)
endforeach()

function(mavuq_c_test name)
  add_executable(${name} ${name}.c)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/core)
  target_link_libraries(${name} PRIVATE mavuq_flags mavuq ${MATH_LIBRARY})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

mavuq_c_test(test_plant)
mavuq_c_test(test_params)
mavuq_c_test(test_loader)
target_compile_definitions(test_loader PRIVATE
  PUSH_PLUGIN="$<TARGET_FILE:test_plugin_push>"
  WRONG_ABI_PLUGIN="$<TARGET_FILE:test_plugin_wrong_abi>"
  NO_ENTRY_PLUGIN="$<TARGET_FILE:test_plugin_no_entry>")

# Lua tests: each script asserts what it checks; mavuq exits non-zero on failure.
set(_lua_dir ${CMAKE_CURRENT_SOURCE_DIR}/lua)
foreach(t openloop bad_input)
  add_test(NAME lua_${t} COMMAND mavuq_shell ${_lua_dir}/${t}.lua)
endforeach()
