#include "plumb/core/qc.hpp"

#include <fmt/format.h>

#include <cmath>

#include <plumb/core/correction.hpp>
#include <plumb/core/error.hpp>

namespace plumb {

void validate(const FrameQc& qc) {
  for (const auto& [name, v] : {std::pair{"g_total", qc.g_total}, std::pair{"b_total", qc.b_total}})
    if (v && !(std::isfinite(*v) && *v > 0))
      throw ParameterError(name, fmt::format("an expected magnitude must be a finite number > 0, got {}", *v));
  if (qc.dip_deg && !(*qc.dip_deg >= -90 && *qc.dip_deg <= 90))
    throw ParameterError("dip_deg", fmt::format("a dip is in [-90, 90] deg, got {}", *qc.dip_deg));
  for (const auto& [name, v] : {std::pair{"g_tol", qc.g_tol}, std::pair{"b_tol", qc.b_tol}})
    if (!(v > 0 && v < 1)) throw ParameterError(name, fmt::format("a relative tolerance is in (0, 1), got {}", v));
  if (!(qc.dip_tol_deg > 0 && qc.dip_tol_deg <= 90))
    throw ParameterError("dip_tol_deg", fmt::format("a dip tolerance is in (0, 90] deg, got {}", qc.dip_tol_deg));
}

unsigned qc_flags(const FrameQc& qc, double g_total, double b_total, double dip_deg) {
  unsigned flags = 0;
  // Written so that a NaN compares false: not computed is not off.
  if (qc.g_total && std::fabs(g_total - *qc.g_total) > qc.g_tol * *qc.g_total)
    flags |= unsigned(CorrectionFlag::gtotal_off);
  if (qc.b_total && std::fabs(b_total - *qc.b_total) > qc.b_tol * *qc.b_total)
    flags |= unsigned(CorrectionFlag::btotal_off);
  if (qc.dip_deg && std::fabs(dip_deg - *qc.dip_deg) > qc.dip_tol_deg) flags |= unsigned(CorrectionFlag::dip_off);
  return flags;
}

void apply_qc(const FrameQc& qc, AnglesBlock& b) {
  if (!qc.any()) return;
  for (std::size_t i = 0; i < b.size(); ++i) b.flags[i] |= qc_flags(qc, b.g_total[i], b.b_total[i], b.dip_deg[i]);
}

}  // namespace plumb
