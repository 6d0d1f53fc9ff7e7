cmake_minimum_required(VERSION 3.25)
project(sensornet VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Fixed laser sensors and a mobile robot mapping a building over DDS")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The real laser data the tests, scenarios and benchmarks read: the repository's own data/
# (data/README.md gives its provenance).
set(SENSORNET_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(SENSORNET_WERROR "Treat warnings as errors (on in CI)" OFF)
option(SENSORNET_BUILD_TESTS "Build the tests" ON)
option(SENSORNET_BUILD_BENCH "Build the benchmarks" ON)
# Only sensor_node and the libraries it links: no robot_node, fusion_server, tools, tests
# or benchmarks, so neither PCL nor OpenCV is looked for (the aarch64 cross build,
# deploy/cross/build-aarch64.sh).
option(SENSORNET_SENSOR_ONLY "Configure only sensor_node and what it links" OFF)
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (`make sanitize`: build
# folder build-asan, docs/reliability.md). Every target of the tree, compiled and linked.
option(SENSORNET_SANITIZE "Build everything with ASan + UBSan" OFF)
# The libFuzzer targets tests/fuzz/ (clang only; bench/fuzz/run-fuzz.sh configures a build
# folder of its own): every library instrumented for coverage, ASan and UBSan; the fuzz_<name>
# executables linked with libFuzzer.
option(SENSORNET_FUZZ "Build the libFuzzer targets fuzz_<name> (clang)" OFF)
# Eigen takes malloc as 16-byte aligned except under ASan (__SANITIZE_ADDRESS__), where it
# pads allocations itself; Debian's libceres.a was built without ASan and frees with plain
# free() what our instrumented copies of Eigen's inline aligned_malloc padded ("attempting
# free on address which was not malloc()-ed" in ceres' sparse Cholesky). ASan's malloc is 16-
# byte aligned on x86_64, so both sides agree on malloc as it is.
if(SENSORNET_SANITIZE OR SENSORNET_FUZZ)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(SENSORNET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
endif()
if(SENSORNET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SENSORNET_FUZZ needs clang (CC=clang CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SensornetWarnings)
include(SensornetLayers)

find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)

configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sensornet/version.hpp @ONLY)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(sensor_node)
if(NOT SENSORNET_SENSOR_ONLY)
  add_subdirectory(robot_node)
  add_subdirectory(fusion_server)
  add_subdirectory(tools)
endif()

# Install layout (docs/deploy.md): the node binaries in bin/ (each folder's install(TARGETS)),
# the entrypoint of the container image, the configs in etc/sensornet/, the systemd units in
# lib/systemd/system (their paths filled in for the prefix given at install time), the
# system user in lib/sysusers.d, the Hokuyo udev rule in lib/udev/rules.d.
install(PROGRAMS deploy/docker/sensornet-entrypoint DESTINATION bin)
file(GLOB SENSORNET_CONFIGS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/deploy/config/*.yaml)
install(FILES ${SENSORNET_CONFIGS} DESTINATION etc/sensornet)
install(FILES deploy/udev/99-sensornet-hokuyo.rules DESTINATION lib/udev/rules.d)
install(FILES deploy/systemd/sensornet.sysusers DESTINATION lib/sysusers.d RENAME sensornet.conf)
install(CODE "set(SENSORNET_UNITS_IN \"${CMAKE_CURRENT_SOURCE_DIR}/deploy/systemd\")
set(SENSORNET_UNITS_OUT \"${CMAKE_CURRENT_BINARY_DIR}/deploy/systemd\")")
install(CODE [[
  set(SENSORNET_BIN "${CMAKE_INSTALL_PREFIX}/bin")
  set(SENSORNET_ETC "${CMAKE_INSTALL_PREFIX}/etc/sensornet")
  foreach(unit sensornet-sensor@.service sensornet-robot.service sensornet-fusion.service)
    configure_file("${SENSORNET_UNITS_IN}/${unit}.in" "${SENSORNET_UNITS_OUT}/${unit}" @ONLY)
    file(INSTALL DESTINATION "${CMAKE_INSTALL_PREFIX}/lib/systemd/system" TYPE FILE
         FILES "${SENSORNET_UNITS_OUT}/${unit}")
  endforeach()
]])

if(SENSORNET_BUILD_TESTS AND NOT SENSORNET_SENSOR_ONLY)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SENSORNET_BUILD_BENCH AND NOT SENSORNET_SENSOR_ONLY)
  add_subdirectory(bench)
endif()

# No target under common/ or a node folder links one under tools/, tests/ or bench/.
sensornet_check_layers()
