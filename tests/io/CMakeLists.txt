# The atomic file writer (common/io). The full-disk shim is linked in, not preloaded: the
# tests arm it with setenv() around the writes that must fail.
sensornet_test(io_test atomic_file_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/full_disk.cpp)
target_link_libraries(io_test PRIVATE sensornet_io Threads::Threads ${CMAKE_DL_LIBS})
