# Finds the OpenCV modules korevo uses from Debian's per-module -dev packages
# (libopencv-core-dev, libopencv-imgproc-dev). Those packages ship no
# OpenCVConfig.cmake (only libopencv-dev does, and it pulls in VTK), so this
# makes one imported target per module: OpenCV::core, OpenCV::imgproc, ...
#   find_package(OpenCVModules REQUIRED COMPONENTS core imgproc)
find_path(OpenCVModules_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(OpenCVModules_FOUND TRUE)
foreach(module IN LISTS OpenCVModules_FIND_COMPONENTS)
  find_library(OpenCVModules_${module}_LIBRARY opencv_${module})
  if(NOT OpenCVModules_${module}_LIBRARY OR NOT OpenCVModules_INCLUDE_DIR)
    set(OpenCVModules_FOUND FALSE)
    if(OpenCVModules_FIND_REQUIRED)
      message(FATAL_ERROR "OpenCV module ${module} not found: run scripts/install-deps.sh")
    endif()
    continue()
  endif()
  if(NOT TARGET OpenCV::${module})
    add_library(OpenCV::${module} UNKNOWN IMPORTED GLOBAL)
    set_target_properties(OpenCV::${module} PROPERTIES
      IMPORTED_LOCATION ${OpenCVModules_${module}_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${OpenCVModules_INCLUDE_DIR})
  endif()
endforeach()
