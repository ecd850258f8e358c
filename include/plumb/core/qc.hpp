// plumb/core/qc.hpp - quality control of each frame: its |G|, |B| and magnetic
// dip against the values they should have (docs/formats.md, "Outputs of
// angles and correct"; docs/logging.md, "FLAG"). A frame whose |G| is off
// was read while the tool accelerated (a shock, a jar) or by a failing
// accelerometer; a |B| or dip off shows magnetic interference (casing, a
// magnetised drill string) or a failing magnetometer. Its angles are still
// written, and flagged gtotal_off, btotal_off or dip_off: not silently used.
//
// The dip is asin(g . f) of the unit readings (plumb/core/angles.hpp: dip_rad),
// the angle between the field and the horizontal plane, positive down
// (docs/conventions.md); it needs no unit, |G| and |B| are in the triads'.
#pragma once

#include <optional>

#include <plumb/core/frame_block.hpp>

namespace plumb {

/// Default tolerances (docs/formats.md, "QC flags", says why): |G| within
/// 0.6 % of its expected value (gravity itself differs by 0.53 % between the
/// equator and the poles, so one expected value serves every site, and a
/// healthy accelerometer adds less than 0.1 %), |B| within 0.6 % (300 nT of
/// a 50 000 nT field, a common MWD survey acceptance) and the dip within
/// 0.45 deg (the same surveys' acceptance).
inline constexpr double default_g_tol = 0.006;
inline constexpr double default_b_tol = 0.006;
inline constexpr double default_dip_tol_deg = 0.45;

/// What a frame's magnitudes and dip should be; a check without its
/// expected value is not made.
struct FrameQc {
  std::optional<double> g_total;             ///< expected |G|, the unit of the accelerometer triad (finite > 0)
  std::optional<double> b_total;             ///< expected |B|, the unit of the magnetometer triad (finite > 0)
  std::optional<double> dip_deg;             ///< expected dip, deg, [-90, 90], positive down
  double g_tol = default_g_tol;              ///< |G| is off when ||G| - g_total| > g_tol x g_total; (0, 1)
  double b_tol = default_b_tol;              ///< likewise for |B|; (0, 1)
  double dip_tol_deg = default_dip_tol_deg;  ///< the dip is off when |dip - dip_deg| > dip_tol_deg; (0, 90]

  bool any() const noexcept { return g_total || b_total || dip_deg; }
};

/// ParameterError("g_total", "b_total", "dip_deg", "g_tol", "b_tol" or
/// "dip_tol_deg") for a value outside the range its field states.
void validate(const FrameQc& qc);

/// The CorrectionFlag bits gtotal_off, btotal_off, dip_off of one frame's
/// |G|, |B| and dip (deg). A value that is NaN (not computed: no
/// magnetometer, a NULL input) is never flagged.
unsigned qc_flags(const FrameQc& qc, double g_total, double b_total, double dip_deg);

/// qc_flags of every frame of `b`, added to b.flags: the one place both the
/// frame-by-frame and the block path decide them.
void apply_qc(const FrameQc& qc, AnglesBlock& b);

}  // namespace plumb
