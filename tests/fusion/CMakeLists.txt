if(NOT SENSORNET_SHARED_DATA)
  if(EXISTS "${PROJECT_SOURCE_DIR}/../shared/data")
    set(SENSORNET_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data")
  else()
    set(SENSORNET_SHARED_DATA "/work/shared/data")
  endif()
endif()

foreach(t registration_pipeline_test map_joiner_test fusion_core_test)
  sensornet_test(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE sensornet_fusion sensornet_sensor_core sensornet_sim
                        sensornet_worlds sensornet_logs)
  target_compile_definitions(${t} PRIVATE SENSORNET_SHARED_DATA="${SENSORNET_SHARED_DATA}")
endforeach()
