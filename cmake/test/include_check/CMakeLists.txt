# The include check (cmake/check_layer_includes.cmake) on a fake tree, src/ here: one unit per
# rule, each expected to pass or to fail naming the file, the line and the fix. The layers are
# the folders of src/: low (public low.h, internal detail/secret.h, test/helper.h) and
# test_support; each other folder is the unit of one case, with the DEPS given below.
set(root ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(rel cmake/test/include_check/src)

# include_check_case(NAME UNIT DEPS TEST_DEPS BELOW EXPECT): EXPECT empty: the check passes;
# else a regular expression its failure output matches.
function(include_check_case name unit deps test_deps below expect)
  set(manifest ${CMAKE_CURRENT_BINARY_DIR}/${name}_manifest.cmake)
  maglev_include_manifest(${manifest} ${unit} ${root}/${unit} ${root} ${CMAKE_CURRENT_LIST_FILE}
                          "${deps}" "${test_deps}" "${below}" OFF)
  add_test(NAME include_check.${name}
           COMMAND ${CMAKE_COMMAND} -DMANIFEST=${manifest} -P ${MAGLEV_INCLUDE_CHECK})
  set_tests_properties(include_check.${name} PROPERTIES LABELS cmake)
  if(expect)
    set_tests_properties(include_check.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${expect}")
  endif()
endfunction()

include_check_case(declared good low test_support "low" "")
include_check_case(undeclared undeclared "" "" "low"
  "${rel}/undeclared/a.cpp:3: #include \"low/low.h\": undeclared does not declare low, add it to DEPS")
include_check_case(upward upward low "" "low"
  "${rel}/upward/a.cpp:2: #include \"good/good.h\": good is not below upward")
include_check_case(internal internal low "" "low"
  "${rel}/internal/a.cpp:2: #include \"low/detail/secret.h\": low/detail/ holds headers internal")
include_check_case(unused unused low "" "low"
  "unused declares low in DEPS, but no source file")
include_check_case(listed_twice good low "test_support;low" "low"
  "good lists low in both DEPS and TEST_DEPS")
include_check_case(relative relative low "" "low"
  "${rel}/relative/a.cpp:2: #include \"../low/low.h\": a relative include")
include_check_case(support_in_source support_in_source "low;test_support" "" "low"
  "${rel}/support_in_source/a.cpp:2: #include \"test_support/plants.h\": the test_support layer is for tests")
include_check_case(foreign_test foreign_test low "" "low"
  "${rel}/foreign_test/a.cpp:2: #include \"low/test/helper.h\": test code of the low layer")
