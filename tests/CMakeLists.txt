find_package(GTest REQUIRED)
include(GoogleTest)

# The tests' own helpers (support/, headers only) over the harness they share with the
# benchmarks (tools/testing).
add_library(sensornet_test_support INTERFACE)
target_include_directories(sensornet_test_support INTERFACE support)
target_link_libraries(sensornet_test_support INTERFACE sensornet_testing)

add_executable(dds_peer dds/dds_peer.cpp)
target_link_libraries(dds_peer PRIVATE sensornet_test_support)
sensornet_warnings(dds_peer)

# sensornet_test(name sources... [FIXTURES fixture]): a GoogleTest binary, each test case its
# own ctest (each requiring the ctest fixture, when given).
function(sensornet_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "FIXTURES" "")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE sensornet_test_support GTest::gtest_main)
  sensornet_warnings(${name})
  if(arg_FIXTURES)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30
      PROPERTIES TIMEOUT 180 FIXTURES_REQUIRED ${arg_FIXTURES})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 180)
  endif()
endfunction()

# The offline determinism chain: a scenario recording (scenario.record_rooms_loop,
# fixture offline_recording), robot_node over it (robot_node.offline_runs, offline_robot) and
# fusion_server over both (fusion_server.offline_runs, offline_fusion), each run twice into
# this directory; the tests in robot_node/ and fusion_server/ compare what they wrote.
set(SENSORNET_OFFLINE_DIR ${CMAKE_CURRENT_BINARY_DIR}/offline)
# LD_PRELOAD shim aborting any process that opens an IP socket: offline runs make no DDS
# participant.
add_library(sensornet_no_network MODULE support/no_network.cpp)
target_link_libraries(sensornet_no_network PRIVATE ${CMAKE_DL_LIBS})
sensornet_warnings(sensornet_no_network)
# LD_PRELOAD shim making a directory a full disk (support/full_disk.cpp): outputs that cannot
# be written.
add_library(sensornet_full_disk MODULE support/full_disk.cpp)
target_link_libraries(sensornet_full_disk PRIVATE ${CMAKE_DL_LIBS})
sensornet_warnings(sensornet_full_disk)

sensornet_test(dds_api_test dds/dds_api_test.cpp)
sensornet_test(dds_roundtrip_test dds/dds_roundtrip_test.cpp)
sensornet_test(dds_interop_test dds/dds_interop_test.cpp)
sensornet_test(dds_serialized_test dds/dds_serialized_test.cpp)
# Fast DDS Discovery Server clients (the server is fastdds-tools' `fastdds discovery`).
# The server binary itself: the `fastdds` wrapper (python) does not pass SIGTERM on.
find_program(SENSORNET_FASTDDS_TOOL fast-discovery-server)
sensornet_test(dds_discovery_server_test dds/dds_discovery_server_test.cpp)
target_compile_definitions(dds_discovery_server_test PRIVATE
  SENSORNET_FASTDDS_TOOL="$<IF:$<BOOL:${SENSORNET_FASTDDS_TOOL}>,${SENSORNET_FASTDDS_TOOL},/nonexistent/fastdds>")
# Its own main (a network namespace entered before any thread; the peer process is itself).
add_executable(dds_fragment_test dds/dds_fragment_test.cpp)
target_link_libraries(dds_fragment_test PRIVATE sensornet_test_support GTest::gtest)
sensornet_warnings(dds_fragment_test)
gtest_discover_tests(dds_fragment_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 180)
# The wire codec against both vendors' serializers (reaches into the backends' private headers).
foreach(vendor fastdds cyclone)
  add_library(vendor_bytes_${vendor} STATIC dds/vendor_bytes_${vendor}.cpp
    ${PROJECT_SOURCE_DIR}/common/dds/src/${vendor}/convert.cpp)
  target_include_directories(vendor_bytes_${vendor} PRIVATE ${PROJECT_SOURCE_DIR}/common/dds/src)
  target_link_libraries(vendor_bytes_${vendor} PUBLIC sensornet_dds_tables sensornet_idl_${vendor})
  sensornet_warnings(vendor_bytes_${vendor})
endforeach()
sensornet_test(cdr_test dds/cdr_test.cpp)
target_link_libraries(cdr_test PRIVATE vendor_bytes_fastdds vendor_bytes_cyclone)
target_compile_definitions(dds_interop_test PRIVATE SENSORNET_DDS_PEER="$<TARGET_FILE:dds_peer>")
add_dependencies(dds_interop_test dds_peer)

sensornet_test(demo_smoke_test tools/demo_smoke_test.cpp)
target_compile_definitions(demo_smoke_test PRIVATE
  SENSORNET_DEMO_PUBLISHER="$<TARGET_FILE:sensornet-demo-publisher>"
  SENSORNET_DEMO_SUBSCRIBER="$<TARGET_FILE:sensornet-demo-subscriber>")
add_dependencies(demo_smoke_test sensornet-demo-publisher sensornet-demo-subscriber)

# sensornet_cli_tests(binary...): each answers --version ("sensornet X.Y.Z") and --help.
function(sensornet_cli_tests)
  foreach(binary ${ARGN})
    add_test(NAME ${binary}.version COMMAND ${binary} --version)
    set_tests_properties(${binary}.version PROPERTIES PASS_REGULAR_EXPRESSION "^sensornet ${PROJECT_VERSION}")
    add_test(NAME ${binary}.help COMMAND ${binary} --help)
    set_tests_properties(${binary}.help PROPERTIES PASS_REGULAR_EXPRESSION "Usage:")
  endforeach()
endfunction()
sensornet_cli_tests(sensornet-demo-publisher sensornet-demo-subscriber sensornet-world sensornet-dds-bench)

sensornet_test(config_node_test config/config_node_test.cpp)
target_link_libraries(config_node_test PRIVATE sensornet_config)
sensornet_test(config_helpers_test config/config_helpers_test.cpp)
target_link_libraries(config_helpers_test PRIVATE sensornet_config)
# sensornet-pki (tools/pki): the role table, the documents, the deployment file, and init /
# check / rotate / revoke / add with the real openssl (the binary run for its exit codes).
sensornet_test(pki_test pki/pki_test.cpp)
target_link_libraries(pki_test PRIVATE sensornet_pki)
target_compile_definitions(pki_test PRIVATE SENSORNET_PKI="$<TARGET_FILE:sensornet-pki>")
add_dependencies(pki_test sensornet-pki)
sensornet_cli_tests(sensornet-pki)
# DDS Security on both vendors, with identities sensornet-pki makes.
sensornet_test(dds_security_test dds/dds_security_test.cpp)
add_executable(dds_security_peer dds/dds_security_peer.cpp)
target_link_libraries(dds_security_peer PRIVATE sensornet_test_support)
sensornet_warnings(dds_security_peer)
target_link_libraries(dds_security_test PRIVATE sensornet_mcap)
target_compile_definitions(dds_security_test PRIVATE SENSORNET_PKI="$<TARGET_FILE:sensornet-pki>"
  SENSORNET_SECURITY_PEER="$<TARGET_FILE:dds_security_peer>"
  SENSORNET_RECORD="$<TARGET_FILE:sensornet-record>")
add_dependencies(dds_security_test sensornet-pki dds_security_peer sensornet-record)
# No plaintext scan ranges on the wire with payload encryption (its own main: a network
# namespace entered before any thread; its peers are itself).
add_executable(dds_security_wire_test dds/dds_security_wire_test.cpp)
target_link_libraries(dds_security_wire_test PRIVATE sensornet_test_support GTest::gtest)
sensornet_warnings(dds_security_wire_test)
target_compile_definitions(dds_security_wire_test PRIVATE
  SENSORNET_PKI="$<TARGET_FILE:sensornet-pki>")
add_dependencies(dds_security_wire_test sensornet-pki)
gtest_discover_tests(dds_security_wire_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 180)
add_subdirectory(app)
add_subdirectory(io)
add_subdirectory(validation)
add_subdirectory(mapping)
add_subdirectory(lidar)
add_subdirectory(logs)
add_subdirectory(sim)
add_subdirectory(sensor_node)
add_subdirectory(eval)
add_subdirectory(parallel)
add_subdirectory(pose_graph)
add_subdirectory(slam)
add_subdirectory(backend)
add_subdirectory(robot_sim)
add_subdirectory(sim_robot)
add_subdirectory(robot_node)
add_subdirectory(fusion_server)
add_subdirectory(fusion)
add_subdirectory(registration)
add_subdirectory(scenario)
add_subdirectory(mcap)
add_subdirectory(deploy)
add_subdirectory(record)
add_subdirectory(viz)
add_subdirectory(bridge)
add_subdirectory(ros2)
add_subdirectory(repo)
add_subdirectory(fuzz)
