# MCAP file format (https://mcap.dev/spec): our own writer and reader, zstd/lz4 chunks. No DDS.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

add_library(sensornet_mcap STATIC
  src/format.cpp
  src/writer.cpp
  src/reader.cpp)
target_include_directories(sensornet_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_compile_features(sensornet_mcap PUBLIC cxx_std_20)
target_link_libraries(sensornet_mcap PRIVATE PkgConfig::ZSTD PkgConfig::LZ4)
sensornet_warnings(sensornet_mcap)
