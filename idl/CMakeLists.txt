# Wire types, generated at build time for both vendors and never committed:
#  - sensornet_idl_fastdds: fastddsgen C++ types + PubSubTypes (no -typeobject:
#    Cyclone 0.10 rejects Fast DDS's TYPE_INFORMATION and would never match).
#  - sensornet_idl_cyclone: idlc C types + topic descriptors, compiled as C.
# The two live in separate folders because both generators name files after the IDL.

set(SENSORNET_IDL_FILES
  Common LaserScan OccupancyGrid Odometry RobotPose SensorPoseEstimate NodeStatus MotionEvent
  RobotGraph)

set(_idl_paths "")
foreach(name ${SENSORNET_IDL_FILES})
  list(APPEND _idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
endforeach()
set(SENSORNET_IDL_PATHS ${_idl_paths} PARENT_SCOPE)

# --- Fast DDS -------------------------------------------------------------------
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(_fd_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
set(_fd_outputs "")
foreach(name ${SENSORNET_IDL_FILES})
  list(APPEND _fd_outputs ${_fd_dir}/${name}.cxx ${_fd_dir}/${name}PubSubTypes.cxx)
endforeach()
add_custom_command(
  OUTPUT ${_fd_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_fd_dir}
  # -cs: identifiers are case-sensitive (a member `Header header` is legal).
  COMMAND ${FASTDDSGEN} -cs -replace -d ${_fd_dir} ${_idl_paths} > ${_fd_dir}/fastddsgen.log
  DEPENDS ${_idl_paths}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "fastddsgen: generating Fast DDS types"
  VERBATIM)
add_library(sensornet_idl_fastdds STATIC ${_fd_outputs})
target_include_directories(sensornet_idl_fastdds SYSTEM PUBLIC ${_fd_dir})
target_link_libraries(sensornet_idl_fastdds PUBLIC fastrtps fastcdr)
set_target_properties(sensornet_idl_fastdds PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- Cyclone DDS ----------------------------------------------------------------
find_program(IDLC idlc REQUIRED)
set(_cy_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclone)
set(_cy_outputs "")
foreach(name ${SENSORNET_IDL_FILES})
  set(_out ${_cy_dir}/${name}.c ${_cy_dir}/${name}.h)
  add_custom_command(
    OUTPUT ${_out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_cy_dir}
    COMMAND ${IDLC} -x final -o ${_cy_dir} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
    DEPENDS ${_idl_paths}
    COMMENT "idlc: generating Cyclone DDS types for ${name}.idl"
    VERBATIM)
  list(APPEND _cy_outputs ${_cy_dir}/${name}.c)
endforeach()
add_library(sensornet_idl_cyclone STATIC ${_cy_outputs})
target_include_directories(sensornet_idl_cyclone SYSTEM PUBLIC ${_cy_dir})
target_link_libraries(sensornet_idl_cyclone PUBLIC CycloneDDS::ddsc)
set_target_properties(sensornet_idl_cyclone PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE C)

# --- IDL text, for tools that describe types (e.g. recordings) -------------------
add_custom_target(sensornet_idl_sources SOURCES ${_idl_paths})
