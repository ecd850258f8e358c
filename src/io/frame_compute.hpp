// src/io/frame_compute.hpp - what every path of the log pipeline (the frame
// path, the CSV and the LAS block paths) computes for a block of frames, in
// one place: the base calibration, the angles or the corrector's correction,
// the field's toolfaces (plumb/core/toolface_conventions.hpp), with the
// readings' noise the corrected angles' standard uncertainties, and with the
// well's declination the true azimuths (plumb/core/true_north.hpp).
#pragma once

#include <optional>

#include <plumb/core/base_calibration.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/frame_block.hpp>
#include <plumb/core/toolface_conventions.hpp>
#include <plumb/core/true_north.hpp>
#include <plumb/core/uncertainty.hpp>

namespace plumb {

/// `base`: the base calibration, applied to the raw frames first (in place:
/// `in` then holds the calibrated readings); nullptr: none. `corrector`
/// nullptr: the angles only (station_angles_block); `noise` nullptr: no
/// uncertainties (only with a corrector); `declination_deg` nullopt: no true
/// azimuths.
inline void compute_frames(const BaseCalibration* base, const Corrector* corrector, const ReadingNoise* noise,
                           double tf_switch_deg, std::optional<double> declination_deg, TriadBlock& in,
                           AnglesBlock& out) {
  if (base) apply_base_block(*base, in);
  if (corrector) {
    corrector->correct_block(in, out);
    if (noise) corrected_uncertainty_block(*corrector, in, *noise, out);
  } else {
    station_angles_block(in, out);
  }
  toolface_conventions_block(in, tf_switch_deg, out);
  if (declination_deg) true_azimuth_block(*declination_deg, out);
}

}  // namespace plumb
