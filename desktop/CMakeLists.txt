# The desktop twin: image files, the simulated world (NURBS line, spots), the
# cameras, the robot dynamics, fitness, and whole runs on the simulated board.
find_package(OpenCVModules REQUIRED COMPONENTS core imgproc)
# Image files (PNG) and the camera view's animation (GIF).
find_package(PNG REQUIRED)
find_package(GIF 5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(korevo_desktop STATIC
  src/image_file.cpp src/nurbs.cpp src/world.cpp src/world_file.cpp src/planar_camera.cpp
  src/motor_model.cpp src/line_index.cpp src/simulation.cpp src/camera_noise.cpp src/run.cpp src/twin.cpp src/top_view.cpp src/view_camera.cpp
  src/gl_camera.cpp src/osmesa_context.cpp src/calibration_fit.cpp src/toml_patch.cpp src/hil_run.cpp src/frame_comparison.cpp
  src/assessment.cpp)
target_include_directories(korevo_desktop PUBLIC include)
target_link_libraries(korevo_desktop
  PUBLIC korevo_core korevo_config korevo_hal_sim korevo_controller korevo_calibration korevo_hil Eigen3::Eigen
  PRIVATE PkgConfig::OSMESA OpenCV::core OpenCV::imgproc PNG::PNG GIF::GIF)
