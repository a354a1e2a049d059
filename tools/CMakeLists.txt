# One thin main per tool: options -> library calls -> report.
foreach(tool voro-analyze fit-eos dem-pack)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
