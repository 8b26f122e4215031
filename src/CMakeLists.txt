# maglev::core — models, M(z) and L(x), special functions, SUNDIALS simulation,
# equilibrium and linear analysis, file formats. Each concept folder adds its sources.
add_library(maglev_core STATIC)
add_library(maglev::core ALIAS maglev_core)
target_include_directories(maglev_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(maglev_core PUBLIC MAGLEV_VERSION="${PROJECT_VERSION}")
# nlohmann_json is private: only the results layer (results/results_json.cc) reads and writes
# JSON. Of Ceres the core needs only the header ceres/jet.h (no glog, gflags or libceres).
target_link_libraries(maglev_core
  PUBLIC Eigen3::Eigen Boost::headers
  PRIVATE $<BUILD_INTERFACE:maglev_warnings> tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PkgConfig::MATIO
          SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
target_include_directories(maglev_core SYSTEM PRIVATE
  $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)

add_subdirectory(common)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(special)
add_subdirectory(inductance)
add_subdirectory(ring)
add_subdirectory(tuned_lc)
add_subdirectory(ball_levitator)
add_subdirectory(results)
add_subdirectory(signal)
add_subdirectory(rig)
