# sensornet_warnings(target): the project's warning set, errors when SENSORNET_WERROR.
# Generated IDL code is compiled without it (it is not ours to fix).
function(sensornet_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                         -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused
                         -Woverloaded-virtual -Wconversion -Wsign-conversion
                         -Wdouble-promotion -Wformat=2)
  if(SENSORNET_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
