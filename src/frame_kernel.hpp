// Internal: the vector loops of the block kernel (frame_block.cpp), shared
// by station_angles_block and Corrector::correct_block (correction.cpp),
// which runs the table lookup between them frame by frame.
#pragma once

#include <cstddef>
#include <vector>

#include "plumb/frame_block.hpp"
#include "plumb/residual_model.hpp"

namespace plumb::detail {

/// Per-frame intermediate values of a block (one array per quantity, n
/// frames), owned by the calling thread (frame_scratch()).
struct FrameScratch {
  std::vector<double> ux, uy, uz;  ///< unit G from the angles: (sin inc sin tf, sin inc cos tf, cos inc)
  std::vector<double> h, ct;       ///< sin(inc), cos(inc) (a unit pair)
  std::vector<double> fx, fy, fz;  ///< unit B (garbage where b_total is NaN)
  std::vector<double> inc_rad, tf_rad;
  std::vector<double> tf_corr_rad;  ///< set by the caller between the passes; NaN: none
  std::vector<double> model_dphi_deg, model_sd_deg;
  void resize(std::size_t n);
};

/// This thread's scratch (reused from block to block: no allocation in steady state).
FrameScratch& frame_scratch();

/// Pass 1: station_angles of every frame into `out` (its station arrays and
/// flags resized to in.size()), and, when s is not null, the intermediate
/// values into *s (resized to in.size()). A frame whose G has zero length or
/// is not finite has NaN everywhere (g_total NaN marks it) and flags 0.
void angles_kernel(const TriadBlock& in, AnglesBlock& out, FrameScratch* s);

/// Method model: s.model_dphi_deg = the model's absolute correction
/// -e_model (deg; 0 where e_model is undefined) and, when with_sd,
/// s.model_sd_deg = ResidualModel::toolface_sd_rad in deg (NaN where
/// undefined), from the unit readings of pass 1.
void model_kernel(const ResidualModel& m, std::size_t n, FrameScratch& s, bool with_sd);

/// Pass 3: azi_corr_deg from s.tf_corr_rad, the unit B and the inclination
/// (consistent eq. 3); NaN where tf_corr or B is undefined or the field's
/// horizontal part vanishes. out.azi_corr_deg resized to n.
void corrected_azimuth_kernel(const FrameScratch& s, std::size_t n, AnglesBlock& out);

}  // namespace plumb::detail
