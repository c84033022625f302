# The command line: every .cpp here is linked straight into the program, so each verb file's
# static registration (app/verb_registry.h) is kept by the linker.
file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(maglev ${app_srcs})
target_link_libraries(maglev PRIVATE maglev::experiments CLI11::CLI11 maglev_warnings)
target_include_directories(maglev PRIVATE ${PROJECT_SOURCE_DIR}/src)

file(GLOB app_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*_test.cpp)
if(app_tests)
  add_executable(maglev_app_tests ${app_tests})
  target_link_libraries(maglev_app_tests PRIVATE maglev::experiments GTest::gtest GTest::gtest_main
                        GTest::gmock maglev_warnings)
  target_compile_definitions(maglev_app_tests PRIVATE
    MAGLEV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MAGLEV_BINARY="${CMAKE_BINARY_DIR}/bin/maglev"
    MAGLEV_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
  add_dependencies(maglev_app_tests maglev)
  gtest_discover_tests(maglev_app_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app)
endif()
