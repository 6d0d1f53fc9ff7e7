# Deployment checks (docs/deploy.md): the install layout, the compose file, the container
# image's runtime packages. Shell scripts; 77 = skipped (a tool is missing).
find_program(SENSORNET_BASH bash REQUIRED)

add_test(NAME deploy.install_layout
  COMMAND ${SENSORNET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/install_layout.sh
          ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
# More sensors than the demo topology has poses for: refused, naming the range, before any
# process starts or any folder is made (it used to cap at eight in silence).
add_test(NAME deploy.demo_refuses_more_sensors_than_it_has
  COMMAND ${CMAKE_COMMAND} -E env SENSORNET_DEMO_SENSORS=300
          SENSORNET_DEMO_OUT=${CMAKE_CURRENT_BINARY_DIR}/demo-refused
          ${SENSORNET_BASH} ${CMAKE_SOURCE_DIR}/deploy/demo.sh ${CMAKE_BINARY_DIR})
set_tests_properties(deploy.demo_refuses_more_sensors_than_it_has PROPERTIES
  WILL_FAIL FALSE PASS_REGULAR_EXPRESSION "SENSORNET_DEMO_SENSORS=300: the demo topology has 1 to 240 sensors"
  LABELS deploy TIMEOUT 60)
add_test(NAME deploy.compose_config
  COMMAND ${SENSORNET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/compose_config.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(deploy.install_layout deploy.compose_config
  PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS deploy)
# A sanitizer build's binaries link libasan and libubsan (and more of Ceres' dependencies)
# and are never shipped: the image's package list is checked against the release build only.
if(NOT SENSORNET_SANITIZE)
  add_test(NAME deploy.runtime_packages
    COMMAND ${SENSORNET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/runtime_packages.sh ${CMAKE_SOURCE_DIR}
            $<TARGET_FILE:sensor_node> $<TARGET_FILE:robot_node> $<TARGET_FILE:fusion_server>
            $<TARGET_FILE:sensornet-sim-robot> $<TARGET_FILE:sensornet-bridge>
            $<TARGET_FILE:sensornet-ros2>)
  set_tests_properties(deploy.runtime_packages
    PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS deploy)
endif()
# deploy.install_layout runs `cmake --install` of this build tree: every installed target
# must be built (as in `make test`).

# deploy.aarch64_sensor_node: deploy/cross/build-aarch64.sh cross-builds sensor_node for
# aarch64 in BUILD/cross-aarch64 (its arm64 sysroot downloaded once per build tree), checks
# the binary is aarch64, runs `--version` and a 30-scan simulated run on each vendor under
# qemu-user, and this build's sensornet-demo-subscriber must receive the arm64 node's scans
# and map. 77 = skipped (the cross tools or the arm64 packages cannot be had). COST: ctest
# starts it first, so its one-job build overlaps the other tests.
add_test(NAME deploy.aarch64_sensor_node
  COMMAND ${SENSORNET_BASH} ${CMAKE_SOURCE_DIR}/deploy/cross/build-aarch64.sh
          ${CMAKE_BINARY_DIR}/cross-aarch64 --reader $<TARGET_FILE:sensornet-demo-subscriber>)
set_tests_properties(deploy.aarch64_sensor_node PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 1800 LABELS "deploy;cross" COST 100000
  ENVIRONMENT SENSORNET_CROSS_JOBS=1)

# deploy.netns: deploy/netns/run.sh (the demo topology, one network namespace per node, on
# one bridge) with every fault on; ~2.5 min. Skipped (77) where `ip netns add` fails (not
# root). Its own namespaces and a leased DDS domain, so no crosstalk; it runs alone all the
# same: ten nodes at 6x real time need both cores, and a starved run proves nothing.
add_test(NAME deploy.netns
  COMMAND ${SENSORNET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/netns_run.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(deploy.netns PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 420 LABELS deploy RUN_SERIAL TRUE
  REQUIRED_FILES "$<TARGET_FILE:sensor_node>;$<TARGET_FILE:robot_node>;$<TARGET_FILE:fusion_server>;$<TARGET_FILE:sensornet-sim-robot>")

# deploy.netns_building: 24 sensors in namespaces of their own, multicast off and the two
# servers as peers (the building configuration): every sensor discovered and its map held,
# no sensor talking to another, the locks within tolerance. ~1.5 min; alone, like deploy.netns.
add_test(NAME deploy.netns_building
  COMMAND ${SENSORNET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/netns_building.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(deploy.netns_building PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 420 LABELS deploy RUN_SERIAL TRUE
  REQUIRED_FILES "$<TARGET_FILE:sensor_node>;$<TARGET_FILE:robot_node>;$<TARGET_FILE:fusion_server>;$<TARGET_FILE:sensornet-sim-robot>;$<TARGET_FILE:sensornet-world>")

# deploy.secure_demo.VENDOR: `SENSORNET_SECURE=1 make demo`, shortened, on one vendor (the
# two do not interoperate secured: docs/security.md), with an unauthenticated sensor_node
# and recorder on its domain; every sensor locked, nothing exchanged with the intruders.
# Both cores for a minute or two: run alone, like record.demo_replay.
foreach(vendor fastdds cyclonedds)
  add_test(NAME deploy.secure_demo.${vendor}
    COMMAND ${SENSORNET_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/secure_demo.sh ${CMAKE_SOURCE_DIR}
            ${CMAKE_BINARY_DIR} ${vendor})
  set_tests_properties(deploy.secure_demo.${vendor} PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE
    LABELS deploy)
endforeach()
