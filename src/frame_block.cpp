#include "plumb/frame_block.hpp"

#include <cmath>
#include <limits>
#include <optional>

#include "plumb/angles.hpp"
#include "plumb/correction.hpp"

namespace plumb {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

double deg_or_nan(const std::optional<double>& rad) { return rad ? rad_to_deg(*rad) : nan; }

void resize_station(AnglesBlock& out, std::size_t n) {
  for (auto* v : {&out.inc_deg, &out.tf_deg, &out.azi_deg, &out.g_total, &out.b_total, &out.dip_deg}) v->resize(n);
  out.flags.resize(n);
}

std::optional<Vec3<double>> magnetic(const TriadBlock& in, std::size_t i) {
  if (!in.has_magnetic()) return std::nullopt;
  return Vec3<double>{in.bx[i], in.by[i], in.bz[i]};
}

void store_station(AnglesBlock& out, std::size_t i, const std::optional<StationAngles<double>>& s) {
  if (!s) {
    out.inc_deg[i] = out.tf_deg[i] = out.azi_deg[i] = out.g_total[i] = out.b_total[i] = out.dip_deg[i] = nan;
    out.flags[i] = 0;
    return;
  }
  out.inc_deg[i] = rad_to_deg(s->inc_rad);
  out.tf_deg[i] = deg_or_nan(s->tf_rad);
  out.azi_deg[i] = deg_or_nan(s->azi_rad);
  out.g_total[i] = s->g_total;
  out.b_total[i] = s->b_total ? *s->b_total : nan;
  out.dip_deg[i] = deg_or_nan(s->dip_rad);
  out.flags[i] = correction_bits_of_station(s->flags);
}
}  // namespace

unsigned correction_bits_of_station(unsigned station_flags) {
  unsigned out = 0;
  if (station_flags & unsigned(StationFlag::vertical)) out |= unsigned(CorrectionFlag::vertical);
  if (station_flags & unsigned(StationFlag::no_magnetic)) out |= unsigned(CorrectionFlag::no_magnetic);
  return out;
}

// The reference form: station_angles frame by frame (the vector kernel
// replaces it and is held to it by tests/test_frame_block.cpp).
void station_angles_block(const TriadBlock& in, AnglesBlock& out) {
  const std::size_t n = in.size();
  resize_station(out, n);
  out.tf_corr_deg.clear();
  out.azi_corr_deg.clear();
  out.tf_corr_sd_deg.clear();
  for (std::size_t i = 0; i < n; ++i)
    store_station(out, i, station_angles(Vec3<double>{in.gx[i], in.gy[i], in.gz[i]}, magnetic(in, i)));
}

void Corrector::correct_block(const TriadBlock& in, AnglesBlock& out) const {
  const std::size_t n = in.size();
  resize_station(out, n);
  out.tf_corr_deg.resize(n);
  out.azi_corr_deg.resize(n);
  const bool with_sd = residual_model() != nullptr;
  if (with_sd)
    out.tf_corr_sd_deg.resize(n);
  else
    out.tf_corr_sd_deg.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = correct_reading(Vec3<double>{in.gx[i], in.gy[i], in.gz[i]}, magnetic(in, i));
    store_station(out, i, r ? std::optional<StationAngles<double>>(r->angles) : std::nullopt);
    out.tf_corr_deg[i] = r ? deg_or_nan(r->tf_corr_rad) : nan;
    out.azi_corr_deg[i] = r ? deg_or_nan(r->azi_corr_rad) : nan;
    if (r) out.flags[i] = r->flags;
    if (with_sd) {
      const bool corrected =
          r && (r->flags & (unsigned(CorrectionFlag::corrected) | unsigned(CorrectionFlag::extrapolated)));
      const auto sd = corrected ? correction_sd_deg(r->angles.inc_rad, *r->angles.tf_rad) : std::nullopt;
      out.tf_corr_sd_deg[i] = sd ? *sd : nan;
    }
  }
}

}  // namespace plumb
