configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/plumb/version.hpp @ONLY)

add_library(plumb
  axes.cpp
  block_stream.cpp
  calibration_report.cpp
  calibration_table.cpp
  correction.cpp
  cross_validation.cpp
  csv.cpp
  csv_blocks.cpp
  digest.cpp
  error.cpp
  evaluation.cpp
  frame_block.cpp
  frames.cpp
  hermite.cpp
  input_file.cpp
  json_reader.cpp
  las.cpp
  limits.cpp
  linear_surface.cpp
  model_run.cpp
  node_grid.cpp
  noise.cpp
  noise_model.cpp
  output_file.cpp
  process.cpp
  qc.cpp
  random.cpp
  residual_model.cpp
  report_gnuplot.cpp
  report_html.cpp
  report_svg.cpp
  row_locator.cpp
  row_source.cpp
  sensor.cpp
  simulate.cpp
  smoothing.cpp
  spline_surface.cpp
  text_escape.cpp
  triangulation.cpp
  well_log.cpp
)
add_library(plumb::plumb ALIAS plumb)
# The Monte Carlo kernel and the normal generator: OpenMP SIMD loops (no
# OpenMP runtime) and sqrt without errno, so that they vectorize (docs/noise.md).
set_source_files_properties(noise_model.cpp random.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-fopenmp-simd;-fno-math-errno>")
# The block kernel of the angles and the correction (plumb/frame_block.hpp):
# OpenMP SIMD loops, selects that may be computed on both sides
# (-fno-trapping-math: no floating-point exception is ever tested), and no
# fused multiply-add, so that its |G|, |B|, unit readings and g . f are the
# scalar path's bits (src/frame_block.cpp).
set_source_files_properties(frame_block.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-fopenmp-simd;-fno-math-errno;-fno-trapping-math;-ffp-contract=off>")
target_include_directories(plumb PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(plumb PUBLIC cxx_std_20)
target_compile_options(plumb PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)
# Eigen, Boost and nlohmann-json are header-only and used only inside src/: no
# installed header includes them, so a consumer of the installed package does
# not need them (BUILD_INTERFACE keeps them out of plumbTargets.cmake). fmt,
# OpenSSL's libcrypto and Threads are linked into every program using the
# static library: plumbConfig.cmake finds them.
target_link_libraries(plumb PRIVATE fmt::fmt Threads::Threads OpenSSL::Crypto
  $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:Boost::headers> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
set_target_properties(plumb PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(PLUMB_INSTALL)
  install(FILES ${PROJECT_BINARY_DIR}/generated/plumb/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/plumb)
endif()
