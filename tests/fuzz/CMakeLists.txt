# Fuzz targets (docs/reliability.md): tests/fuzz/<name>_fuzz.cpp, each defining
# LLVMFuzzerTestOneInput.
#  - Every build: fuzz_regression_<name>, the target over regression_main.cpp, is ctest
#    fuzz.<name>: every input of corpus/<name>/ (which must not be empty) and crashes/<name>/
#    once.
#  - SENSORNET_FUZZ (clang, bench/fuzz/run-fuzz.sh): fuzz_<name>, the target linked with
#    libFuzzer, ASan and UBSan (the libraries are instrumented by the top CMakeLists.txt).
set(SENSORNET_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(SENSORNET_FUZZ_CRASHES ${CMAKE_CURRENT_SOURCE_DIR}/crashes)

# The regression driver, compiled once.
add_library(sensornet_fuzz_regression_main STATIC regression_main.cpp)
sensornet_warnings(sensornet_fuzz_regression_main)

# The seed inputs (seed_writer.cpp): bench/fuzz/run-fuzz.sh runs it into corpus/.
find_package(ZLIB REQUIRED)
add_executable(fuzz_seed_writer seed_writer.cpp)
target_link_libraries(fuzz_seed_writer PRIVATE sensornet_messages sensornet_mcap sensornet_mapping
  sensornet_lidar ZLIB::ZLIB)
sensornet_warnings(fuzz_seed_writer)

# sensornet_fuzz_target(name libraries...)
function(sensornet_fuzz_target name)
  add_executable(fuzz_regression_${name} ${name}_fuzz.cpp)
  target_link_libraries(fuzz_regression_${name} PRIVATE sensornet_fuzz_regression_main ${ARGN})
  sensornet_warnings(fuzz_regression_${name})
  add_test(NAME fuzz.${name} COMMAND fuzz_regression_${name}
    ${SENSORNET_FUZZ_CORPUS}/${name} ${SENSORNET_FUZZ_CRASHES}/${name})
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 300 LABELS fuzz)
  if(SENSORNET_FUZZ)
    add_executable(fuzz_${name} ${name}_fuzz.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    sensornet_warnings(fuzz_${name})
  endif()
endfunction()

sensornet_fuzz_target(cdr sensornet_messages)
sensornet_fuzz_target(mcap sensornet_mcap)
sensornet_fuzz_target(carmen sensornet_logs)
sensornet_fuzz_target(scip sensornet_lidar)
sensornet_fuzz_target(config sensornet_config sensornet_sensor_node sensornet_robot_node
  sensornet_fusion_server)
sensornet_fuzz_target(map sensornet_mapping)
sensornet_fuzz_target(fusion_driver sensornet_fusion_server spdlog::spdlog)
sensornet_fuzz_target(robot_core sensornet_robot_node spdlog::spdlog)
