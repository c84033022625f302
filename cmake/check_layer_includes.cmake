# cmake -DMANIFEST=<file> [-DSTAMP=<file>] -P check_layer_includes.cmake
#
# Checks the #include "<layer>/..." lines of one unit (a layer under src/, the app, the benchmarks)
# against the layers it declares (cmake/MaglevLayer.cmake writes the manifest). A layer is a
# folder of SOURCE_ROOT; an include whose first path component is no such folder (a system or
# bench-local header) is not checked. The rules:
#   - a source file includes its own layer and the layers in DEPS, nothing else;
#   - a test file (below test/, or every file of a unit with ALL_TESTS) also those in TEST_DEPS;
#   - every layer in DEPS is included by some source file, every one in TEST_DEPS by some test;
#   - no file includes another layer's internal headers (<layer>/detail/...) or test headers
#     (<layer>/test/...: shared test code lives in the test-support layer);
#   - only test files include the test-support layer (TEST_SUPPORT);
#   - no include climbs out of its folder ("../...").
# Every violation is reported as file:line with the fix; any makes the script fail. With STAMP
# set, the stamp file is written on success (the build's record that the check passed).
#
# The manifest sets: UNIT, UNIT_DIR, SOURCE_ROOT, PROJECT_ROOT, LISTS_FILE, DEPS, TEST_DEPS,
# BELOW (the layers defined before this unit), ALL_TESTS (ON/OFF), TEST_SUPPORT (a layer name).
cmake_minimum_required(VERSION 3.25)
if(NOT MANIFEST)
  message(FATAL_ERROR "check_layer_includes: -DMANIFEST=<file> is required")
endif()
include(${MANIFEST})

file(GLOB layer_dirs LIST_DIRECTORIES true RELATIVE ${SOURCE_ROOT} ${SOURCE_ROOT}/*)
set(layers "")
foreach(d IN LISTS layer_dirs)
  if(IS_DIRECTORY ${SOURCE_ROOT}/${d})
    list(APPEND layers ${d})
  endif()
endforeach()

file(GLOB_RECURSE files ${UNIT_DIR}/*.h ${UNIT_DIR}/*.hpp ${UNIT_DIR}/*.cpp ${UNIT_DIR}/*.cc)
list(SORT files)
file(RELATIVE_PATH lists_rel ${PROJECT_ROOT} ${LISTS_FILE})

set(errors "")
set(used_by_sources "")
set(used_by_tests "")
foreach(f IN LISTS files)
  file(RELATIVE_PATH rel ${PROJECT_ROOT} ${f})
  file(RELATIVE_PATH in_unit ${UNIT_DIR} ${f})
  if(ALL_TESTS OR in_unit MATCHES "(^|/)test/")
    set(is_test TRUE)
  else()
    set(is_test FALSE)
  endif()
  # One list element per line: the characters that CMake's list syntax reads (;, [, ], \) are
  # replaced first, so that the element count is the line number.
  file(READ ${f} text)
  string(REPLACE "\\" "/" text "${text}")
  string(REPLACE ";" "," text "${text}")
  string(REPLACE "[" "(" text "${text}")
  string(REPLACE "]" ")" text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(line_no 0)
  foreach(line IN LISTS lines)
    math(EXPR line_no "${line_no} + 1")
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\"")
      continue()
    endif()
    set(header "${CMAKE_MATCH_1}")
    set(where "${rel}:${line_no}: #include \"${header}\"")
    if(header MATCHES "^\\.\\./|/\\.\\./")
      string(APPEND errors "${where}: a relative include that leaves its folder; name the header "
             "by its layer path (\"<layer>/file.h\"), and put code shared by tests and benchmarks "
             "into the ${TEST_SUPPORT} layer\n")
      continue()
    endif()
    if(NOT header MATCHES "^([A-Za-z0-9_]+)/(.*)$")
      continue()
    endif()
    set(layer "${CMAKE_MATCH_1}")
    set(rest "${CMAKE_MATCH_2}")
    if(NOT layer IN_LIST layers)
      continue()
    endif()
    if(layer STREQUAL UNIT)
      continue()
    endif()
    if(rest MATCHES "^detail/")
      string(APPEND errors "${where}: ${layer}/detail/ holds headers internal to the ${layer} "
             "layer; use ${layer}'s public interface, or give ${layer} a public function for "
             "what is needed\n")
      continue()
    endif()
    if(rest MATCHES "^test/")
      string(APPEND errors "${where}: test code of the ${layer} layer; code that tests or "
             "benchmarks of several layers share belongs in the ${TEST_SUPPORT} layer\n")
      continue()
    endif()
    if(layer STREQUAL TEST_SUPPORT AND NOT is_test)
      string(APPEND errors "${where}: the ${TEST_SUPPORT} layer is for tests and benchmarks "
             "only\n")
      continue()
    endif()
    if(layer IN_LIST DEPS)
      if(is_test AND NOT ALL_TESTS)
        list(APPEND used_by_tests ${layer})
      else()
        list(APPEND used_by_sources ${layer})
      endif()
      continue()
    endif()
    if(is_test AND layer IN_LIST TEST_DEPS)
      list(APPEND used_by_tests ${layer})
      continue()
    endif()
    if(is_test)
      set(what "TEST_DEPS")
    else()
      set(what "DEPS")
    endif()
    if(layer IN_LIST BELOW OR layer STREQUAL TEST_SUPPORT)
      string(APPEND errors "${where}: ${UNIT} does not declare ${layer}, add it to ${what} in "
             "${lists_rel}\n")
    else()
      string(APPEND errors "${where}: ${layer} is not below ${UNIT} (the order of the layers "
             "is the top CMakeLists.txt's); an include may only point down: move the code, or "
             "give a lower layer the function it needs\n")
    endif()
  endforeach()
endforeach()

foreach(dep IN LISTS DEPS)
  if(NOT dep IN_LIST used_by_sources)
    string(APPEND errors "${lists_rel}: ${UNIT} declares ${dep} in DEPS, but no source file of "
           "${UNIT} includes a ${dep}/ header")
    if(dep IN_LIST used_by_tests)
      string(APPEND errors " (only its tests do: move it to TEST_DEPS)")
    endif()
    string(APPEND errors "\n")
  endif()
endforeach()
foreach(dep IN LISTS TEST_DEPS)
  if(dep IN_LIST DEPS)
    string(APPEND errors "${lists_rel}: ${UNIT} lists ${dep} in both DEPS and TEST_DEPS\n")
  elseif(NOT dep IN_LIST used_by_tests)
    string(APPEND errors "${lists_rel}: ${UNIT} declares ${dep} in TEST_DEPS, but no test file "
           "of ${UNIT} includes a ${dep}/ header\n")
  endif()
endforeach()

if(errors)
  # Each error indented one space: CMake prints indented lines as they are, without re-wrapping.
  string(STRIP "${errors}" errors)
  string(REPLACE "\n" "\n " errors " ${errors}")
  message(FATAL_ERROR "the includes of ${UNIT} do not match its declared layers:\n${errors}")
endif()
if(STAMP)
  file(WRITE ${STAMP} "")
endif()
