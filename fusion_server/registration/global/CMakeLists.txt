# Global search (issue 5): branch-and-bound correlative matching of a sensor's local
# map against the robot's map, no initial guess needed. No DDS.
add_library(sensornet_global_search STATIC src/global_search.cpp)
target_include_directories(sensornet_global_search PUBLIC include)
target_link_libraries(sensornet_global_search PUBLIC sensornet_messages PRIVATE Threads::Threads)
sensornet_warnings(sensornet_global_search)
