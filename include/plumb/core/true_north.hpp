// plumb/core/true_north.hpp - the azimuths of a block referenced to true
// north: the magnetic azimuth plus the magnetic declination at the well
// (plumb/core/geomagnetic.hpp gives it; docs/survey.md).
#pragma once

#include <plumb/core/frame_block.hpp>

namespace plumb {

/// out.azi_true_deg from out.azi_deg and, when the block was corrected
/// (azi_corr_deg has a value per frame), out.azi_corr_true_deg from
/// out.azi_corr_deg (else it is emptied): the azimuth + `declination_deg`
/// (east positive), in [0, 360); NaN where the magnetic azimuth is NaN.
/// ParameterError("declination_deg") when it is not finite.
void true_azimuth_block(double declination_deg, AnglesBlock& out);

}  // namespace plumb
