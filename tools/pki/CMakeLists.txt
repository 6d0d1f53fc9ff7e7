# sensornet-pki (docs: its --help): the DDS Security files of a deployment for both vendors,
# made with the openssl command-line tool (a runtime dependency, Debian package openssl).
# sensornet_pki: the deployment file, the role table, the governance and permissions
# documents, the openssl runs; the binary is thin and the tests drive both. No DDS library.
add_library(sensornet_pki STATIC src/deployment.cpp src/documents.cpp src/openssl.cpp
  src/pki.cpp)
target_include_directories(sensornet_pki PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(sensornet_pki PUBLIC cxx_std_20)
target_link_libraries(sensornet_pki PUBLIC yaml-cpp spdlog::spdlog)
sensornet_warnings(sensornet_pki)

add_executable(sensornet-pki pki_main.cpp)
target_include_directories(sensornet-pki PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(sensornet-pki PRIVATE sensornet_pki sensornet_app_logging CLI11::CLI11)
sensornet_warnings(sensornet-pki)
install(TARGETS sensornet-pki RUNTIME DESTINATION bin)
