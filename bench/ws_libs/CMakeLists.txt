# sensornet-ws-libs-bench: the bridge's WebSocket workload (one server thread sending binary
# frames of a header + a shared payload to 1 and 8 clients; a text echo) served by Boost.Beast
# (the baseline: what the bridge uses), websocketpp and libwebsockets, in one run. A library
# that is not found is left out (said here and in the bench's output). Not a ctest except
# the --quick run.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig)

add_executable(sensornet-ws-libs-bench ws_libs_bench.cpp)
target_link_libraries(sensornet-ws-libs-bench PRIVATE Boost::headers CLI11::CLI11
                      Threads::Threads)
sensornet_warnings(sensornet-ws-libs-bench)

# websocketpp 0.8.2 (header-only) does not compile as C++20 (template-id constructors,
# rejected since DR 2237): its server is the same source built as C++17 with
# SENSORNET_WS_LIBS_WEBSOCKETPP_PART, an object library linked into the bench.
find_path(SENSORNET_WEBSOCKETPP_INCLUDE_DIR websocketpp/version.hpp)
if(SENSORNET_WEBSOCKETPP_INCLUDE_DIR)
  add_library(sensornet_ws_libs_websocketpp OBJECT ws_libs_bench.cpp)
  set_target_properties(sensornet_ws_libs_websocketpp PROPERTIES CXX_STANDARD 17)
  target_compile_definitions(sensornet_ws_libs_websocketpp
                             PRIVATE SENSORNET_WS_LIBS_WEBSOCKETPP_PART)
  target_include_directories(sensornet_ws_libs_websocketpp SYSTEM
                             PRIVATE ${SENSORNET_WEBSOCKETPP_INCLUDE_DIR})
  target_link_libraries(sensornet_ws_libs_websocketpp PRIVATE Boost::headers Threads::Threads)
  sensornet_warnings(sensornet_ws_libs_websocketpp)
  target_link_libraries(sensornet-ws-libs-bench PRIVATE sensornet_ws_libs_websocketpp)
  target_compile_definitions(sensornet-ws-libs-bench PRIVATE SENSORNET_WS_LIBS_HAVE_WEBSOCKETPP)
else()
  message(STATUS "websocketpp not found (libwebsocketpp-dev): sensornet-ws-libs-bench leaves it out")
endif()

if(PkgConfig_FOUND)
  pkg_check_modules(SENSORNET_LWS IMPORTED_TARGET libwebsockets)
endif()
if(SENSORNET_LWS_FOUND)
  target_link_libraries(sensornet-ws-libs-bench PRIVATE PkgConfig::SENSORNET_LWS)
  target_compile_definitions(sensornet-ws-libs-bench PRIVATE SENSORNET_WS_LIBS_HAVE_LWS)
else()
  message(STATUS "libwebsockets not found (libwebsockets-dev): sensornet-ws-libs-bench leaves it out")
endif()

if(SENSORNET_BUILD_TESTS)
  add_test(NAME bench.ws_libs_quick COMMAND sensornet-ws-libs-bench --quick)
  set_tests_properties(bench.ws_libs_quick PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
endif()
