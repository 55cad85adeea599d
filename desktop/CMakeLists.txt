# The desktop twin: image files now; the simulated world, cameras and robot
# dynamics follow (issue 3).
find_package(OpenCVModules REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(korevo_desktop STATIC src/image_file.cpp)
target_include_directories(korevo_desktop PUBLIC include)
target_link_libraries(korevo_desktop PUBLIC korevo_core PRIVATE OpenCV::core OpenCV::imgcodecs)
