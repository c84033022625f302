# maglev_layer(NAME DEPS dep...): one static library per folder src/NAME, built from every .cpp in
# it, linking only the layers below it; src/NAME/test/*_test.cpp become one GoogleTest program
# maglev_NAME_tests whose tests CTest discovers. A new source or test file needs no CMake edit.
function(maglev_layer name)
  cmake_parse_arguments(L "" "" "DEPS;EXTERNAL" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(srcs)
    add_library(maglev_${name} STATIC ${srcs})
    target_include_directories(maglev_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(maglev_${name} PUBLIC ${L_DEPS} ${L_EXTERNAL} PRIVATE maglev_warnings)
  else()  # a layer with headers only (so far)
    add_library(maglev_${name} INTERFACE)
    target_include_directories(maglev_${name} INTERFACE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(maglev_${name} INTERFACE ${L_DEPS} ${L_EXTERNAL})
  endif()
  add_library(maglev::${name} ALIAS maglev_${name})
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
  if(tests)
    file(GLOB test_support CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_support.cpp)
    add_executable(maglev_${name}_tests ${tests} ${test_support})
    target_link_libraries(maglev_${name}_tests PRIVATE maglev_${name} GTest::gtest GTest::gtest_main
                          GTest::gmock maglev_warnings)
    target_compile_definitions(maglev_${name}_tests PRIVATE
      MAGLEV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      MAGLEV_BINARY="${CMAKE_BINARY_DIR}/bin/maglev"
      MAGLEV_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
    gtest_discover_tests(maglev_${name}_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${name})
  endif()
endfunction()
