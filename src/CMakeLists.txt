configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/plumb/core/version.hpp @ONLY)

# The library is four libraries, each a static library of its own, whose
# dependency direction the build states and tests/layering checks
# (docs/architecture.md):
#   plumb_core    the method: angles, the table and its interpolators, the
#                 correction, the residual model, limits, the noise model,
#                 cross-validation, the evaluation; no file, no process
#   plumb_io      every file format's reader and writer, input and output
#                 files, the block stream, the log pipeline
#   plumb_sim     the virtual sensor and the simulator (reads the sensor file)
#   plumb_report  the report: figures, HTML, the process runner for gnuplot
# core <- io <- sim <- report: each links the one below it, never one above.
# plumb::plumb is the one target a program links: all four.
add_library(plumb_core STATIC
  core/axes.cpp
  core/base_calibration.cpp
  core/base_fit.cpp
  core/calibration.cpp
  core/calibration_table.cpp
  core/correction.cpp
  core/correction_flags.cpp
  core/cross_validation.cpp
  core/error.cpp
  core/evaluation.cpp
  core/frame_block.cpp
  core/geomagnetic.cpp
  core/hermite.cpp
  core/limits.cpp
  core/specification.cpp
  core/linear_surface.cpp
  core/median.cpp
  core/method.cpp
  core/model_run.cpp
  core/node_grid.cpp
  core/noise.cpp
  core/noise_model.cpp
  core/qc.cpp
  core/random.cpp
  core/residual_fit.cpp
  core/residual_model.cpp
  core/stand_reach.cpp
  core/survey.cpp
  core/toolface_conventions.cpp
  core/true_north.cpp
  core/uncertainty.cpp
  core/row_locator.cpp
  core/smoothing.cpp
  core/spline_surface.cpp
  core/text_escape.cpp
  core/triangulation.cpp
)
add_library(plumb_io STATIC
  io/base_file.cpp
  io/base_json.cpp
  io/block_stream.cpp
  io/check_file.cpp
  io/check_results_file.cpp
  io/csv.cpp
  io/csv_blocks.cpp
  io/digest.cpp
  io/evaluation_file.cpp
  io/frames.cpp
  io/input_file.cpp
  io/json_reader.cpp
  io/las.cpp
  io/las_blocks.cpp
  io/log_pipeline.cpp
  io/model_run_file.cpp
  io/noise_file.cpp
  io/output_file.cpp
  io/row_source.cpp
  io/shots_file.cpp
  io/stand_file.cpp
  io/survey_file.cpp
  io/table_file.cpp
  io/well_log.cpp
)
add_library(plumb_sim STATIC
  sim/sensor.cpp
  sim/simulate.cpp
)
add_library(plumb_report STATIC
  report/calibration_report.cpp
  report/certificate.cpp
  report/process.cpp
  report/report_gnuplot.cpp
  report/report_html.cpp
  report/report_svg.cpp
)
# The World Magnetic Model's coefficients, data/wmm/wmm-2025.json as it came,
# compiled into core (src/core/geomagnetic.cpp includes the generated file):
# nothing is read at run time (docs/survey.md).
include(${PROJECT_SOURCE_DIR}/cmake/wmm_coefficients.cmake)
plumb_wmm_coefficients(${PROJECT_SOURCE_DIR}/data/wmm/wmm-2025.json ${PROJECT_BINARY_DIR}/generated_src/wmm2025_coefficients.inc)
target_include_directories(plumb_core PRIVATE ${PROJECT_BINARY_DIR}/generated_src)
set(plumb_libraries plumb_core plumb_io plumb_sim plumb_report)
foreach(lib IN LISTS plumb_libraries)
  target_include_directories(${lib} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_include_directories(${lib} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # the private headers, "<lib>/x.hpp"
  target_compile_features(${lib} PUBLIC cxx_std_20)
  target_compile_options(${lib} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${lib})
endforeach()
# The Monte Carlo kernel and the normal generator: OpenMP SIMD loops (no
# OpenMP runtime) and sqrt without errno, so that they vectorize (docs/noise.md).
set_source_files_properties(core/noise_model.cpp core/random.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-fopenmp-simd;-fno-math-errno>")
# The block kernel of the angles and the correction (plumb/core/frame_block.hpp):
# OpenMP SIMD loops, selects that may be computed on both sides
# (-fno-trapping-math: no floating-point exception is ever tested), and no
# fused multiply-add, so that its |G|, |B|, unit readings and g . f are the
# scalar path's bits (src/core/frame_block.cpp).
set_source_files_properties(core/frame_block.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-fopenmp-simd;-fno-math-errno;-fno-trapping-math;-ffp-contract=off>")
# Eigen, Boost and nlohmann-json are header-only and used only inside src/: no
# installed header includes them, so a consumer of the installed package does
# not need them (BUILD_INTERFACE keeps them out of plumbTargets.cmake). fmt
# Threads and GeographicLib are linked into every program using the static libraries:
# plumbConfig.cmake finds them. The SHA-256 of io is the library's own
# (src/io/digest.hpp), so no crypto library is asked of a consumer.
target_link_libraries(plumb_core PRIVATE fmt::fmt Threads::Threads GeographicLib::GeographicLib
  $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:Boost::headers>)
target_link_libraries(plumb_io PUBLIC plumb_core PRIVATE fmt::fmt Threads::Threads
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_link_libraries(plumb_sim PUBLIC plumb_io PRIVATE fmt::fmt
  $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_link_libraries(plumb_report PUBLIC plumb_sim PRIVATE fmt::fmt
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
add_library(plumb INTERFACE)
target_link_libraries(plumb INTERFACE plumb_report)
add_library(plumb::plumb ALIAS plumb)
if(PLUMB_INSTALL)
  install(FILES ${PROJECT_BINARY_DIR}/generated/plumb/core/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/plumb/core)
endif()
# The library's private headers (src/<lib>/*.hpp), for the project's own
# programs only: the tool, the tests, the benchmarks and the fuzzers.
add_library(plumb_private_headers INTERFACE)
target_include_directories(plumb_private_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
