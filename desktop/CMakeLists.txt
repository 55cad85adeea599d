# The desktop twin: image files, the simulated world (NURBS line, spots);
# cameras, robot dynamics and the simulated board follow (issue 3).
find_package(OpenCVModules REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(korevo_desktop STATIC src/image_file.cpp src/nurbs.cpp src/world.cpp src/planar_camera.cpp)
target_include_directories(korevo_desktop PUBLIC include)
target_link_libraries(korevo_desktop PUBLIC korevo_core Eigen3::Eigen PRIVATE OpenCV::core OpenCV::imgcodecs)
