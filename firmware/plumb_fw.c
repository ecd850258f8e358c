/* plumb_fw.c - see plumb_fw.h: what runs on the target. A port, in float, of
 * the query side of src/triangulation.cpp, src/extrapolate_below.hpp,
 * Corrector::correct_reading (src/correction.cpp) and the angle kernel
 * (include/plumb/angles.hpp), plus the bilinear grid of the spline surface.
 * Sources of the method: the paper's eq. (1)-(2); eq. (3) in its consistent
 * form (docs/conventions.md: as printed it does not round-trip); the table of
 * eq. (5); the "plane through three nodes" of the paper's interpolation
 * section, read as the enclosing triangle of a fixed triangulation
 * (docs/interpolation.md).
 *
 * Everything a table needs is built and validated on the host
 * (plumb_fw_build.c, `plumb export`); here only its CRC-32 is checked, once.
 * Departures from the library, all deliberate:
 *  - single precision throughout (the library: double); the unrolled phi
 *    stays below 4 pi, so orientation tests resolve about 1e-6 rad;
 *  - the readings are not normalised (the angles are ratios of components)
 *    and |G|, |B| are sqrtf of the sum of squares, without hypot's scaling:
 *    a reading whose squared length overflows a float (above 1.8e19) or
 *    underflows to 0 (below about 1e-19) is refused (G) or taken as no
 *    magnetometer (B);
 *  - an undefined azimuth (a = b = 0 in eq. 3) is a flag, PLUMB_FW_NO_AZIMUTH,
 *    where the library returns an empty optional.
 */
#include "plumb_fw.h"

#include <math.h>

#define PLUMB_FW_PI 3.14159265358979323846f
#define PLUMB_FW_TWO_PI (2.0f * PLUMB_FW_PI)
/* Code size: GCC at -Os inlines small helpers called several times. */
#if defined(__GNUC__)
#define PLUMB_FW_NOINLINE __attribute__((noinline))
#else
#define PLUMB_FW_NOINLINE
#endif

/* The eleven scalars the CRC covers are the first 44 bytes of the table. */
typedef char plumb_fw_scalars_are_44_bytes[offsetof(plumb_fw_table, options) + sizeof(plumb_fw_options) == 44 ? 1 : -1];

/* Bitwise CRC-32, reflected: a 1 kB lookup table would cost more flash than
 * the whole corrector, and the check runs once at start-up. */
uint32_t plumb_fw_crc32(uint32_t crc, const void* bytes, size_t n) {
  const unsigned char* p = (const unsigned char*)bytes;
  int k;
  crc = ~crc;
  while (n-- > 0u) {
    crc ^= *p++;
    for (k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

static uint32_t crc_floats(uint32_t crc, const float* a, int32_t n) {
  return a ? plumb_fw_crc32(crc, a, (size_t)n * sizeof(float)) : crc; /* the arrays a method does not use are NULL */
}

uint32_t plumb_fw_table_crc32(const plumb_fw_table* t) {
  const int32_t r = t->rows, j = t->cols, nodes = t->method == PLUMB_FW_GRID ? r * j : r * (j + 1);
  uint32_t crc = plumb_fw_crc32(0u, t, 44u);
  crc = crc_floats(crc, t->phi_rad, nodes);
  crc = crc_floats(crc, t->u, nodes);
  crc = crc_floats(crc, t->v, nodes);
  crc = crc_floats(crc, t->u_range, 2 * j);
  return crc_floats(crc, t->rungs, (r - 1) * (2 * j + 1) * PLUMB_FW_RUNG_FLOATS);
}

/* The sizes bound every read; a NULL array or any other damage changes the
 * CRC (the check covers every value a query can read). */
int plumb_fw_check(const plumb_fw_table* t) {
  if (!t) return PLUMB_FW_E_ARGUMENT;
  if (t->schema != PLUMB_FW_SCHEMA || (t->method != PLUMB_FW_TRIANGULATION && t->method != PLUMB_FW_GRID))
    return PLUMB_FW_E_SCHEMA;
  if (t->rows < 2 || t->cols < 3 || t->rows > PLUMB_FW_MAX_LINES || t->cols > PLUMB_FW_MAX_LINES)
    return PLUMB_FW_E_SIZE;
  return plumb_fw_table_crc32(t) == t->crc32 ? PLUMB_FW_OK : PLUMB_FW_E_CHECKSUM;
}

/* Finite without libm: x - x is 0 for finite x, NaN for NaN and infinities. */
static int finite_f(float x) { return (x - x) == 0.0f; }

/* An angle in deg reduced to [0, 360) (plumb::wrap_2pi in degrees). */
PLUMB_FW_NOINLINE static float wrap_360(float deg) {
  float r = fmodf(deg, 360.0f);
  if (r < 0.0f) r += 360.0f;
  return r >= 360.0f ? 0.0f : r; /* -tiny + 360 rounds to 360 */
}

#define PLUMB_FW_DEG (180.0f / PLUMB_FW_PI)

/* Twice the signed area of (a, b, c) in the (phi, u) plane; > 0 counter-clockwise.
 * a, b point at (phi, u, ...). */
PLUMB_FW_NOINLINE static float orient(const float* a, const float* b, float c_phi, float c_u) {
  return (b[0] - a[0]) * (c_u - a[1]) - (b[1] - a[1]) * (c_phi - a[0]);
}

typedef struct row_point {
  float u, v;
} row_point;

/* The abscissa in which a rule below the lowest row is linear: u itself
 * (linear_log) or q = 1 / sin(theta) (inverse_sine: v = a + c q). */
static float below_abscissa(uint32_t rule, float u) {
  return rule == PLUMB_FW_BELOW_LINEAR_LOG ? u : 1.0f / sinf(expf(u));
}

/* detail::extrapolate_below: the line through both points in the rule's
 * abscissa (hold: v0); every rule returns v0 at u = u0. */
static float extrapolate_below(uint32_t rule, float u, row_point p0, row_point p1) {
  float x0;
  if (rule == PLUMB_FW_BELOW_HOLD) return p0.v;
  x0 = below_abscissa(rule, p0.u);
  return p0.v + (p1.v - p0.v) * ((below_abscissa(rule, u) - x0) / (below_abscissa(rule, p1.u) - x0));
}

/* Row i's polyline at phi in [0, 2 pi) (RowLocator::polyline). Each row is
 * stored with J + 1 nodes, the last the first shifted by 2 pi. */
static row_point row_at(const plumb_fw_table* t, int i, float phi) {
  const int j = t->cols + 1;
  const float* p = t->phi_rad + i * j;
  const float* u = t->u + i * j;
  const float* v = t->v + i * j;
  const float x = phi < p[0] ? phi + PLUMB_FW_TWO_PI : phi; /* in [p[0], p[J]) */
  int lo = 0, hi = j - 1;
  float q;
  row_point out;
  while (hi - lo > 1) { /* p[lo] <= x < p[hi] */
    const int mid = (lo + hi) / 2;
    if (p[mid] <= x)
      lo = mid;
    else
      hi = mid;
  }
  q = (x - p[lo]) / (p[lo + 1] - p[lo]);
  out.u = u[lo] + q * (u[lo + 1] - u[lo]);
  out.v = v[lo] + q * (v[lo + 1] - v[lo]);
  return out;
}

/* Triangulation::evaluate: the row pair by bisection on the row curves at
 * phi (ordered: the rows' u-ranges are disjoint), then the triangle of the
 * strip by bisection on its rungs. */
static float triangulation(const plumb_fw_table* t, float u, float phi, int* region) {
  const int rungs = 2 * t->cols + 1, closing = rungs - 1, top = t->rows - 1;
  int lo = -1, hi = t->rows, a = 0, b = closing;
  const float *strip, *p;
  float q_phi = phi;

  /* row lo's curve at or under u (-1: none), row hi's over it (rows: none) */
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (row_at(t, mid, phi).u <= u)
      lo = mid;
    else
      hi = mid;
  }
  *region = PLUMB_FW_INSIDE;
  if (lo < 0) {
    *region = PLUMB_FW_BELOW;
    return extrapolate_below(t->options.below, u, row_at(t, 0, phi), row_at(t, 1, phi));
  }
  if (lo == top) {
    const row_point r = row_at(t, top, phi);
    if (u > r.u) *region = PLUMB_FW_ABOVE;
    return r.v;
  }

  strip = t->rungs + lo * rungs * PLUMB_FW_RUNG_FLOATS;
  /* side(rung) <= 0: the query is right of (or on) the rung, at larger phi.
   * Place the query in the strip's unrolled turn [rung 0, rung 2J). */
#define PLUMB_FW_SIDE(r) orient(strip + (r)*PLUMB_FW_RUNG_FLOATS, strip + (r)*PLUMB_FW_RUNG_FLOATS + 3, q_phi, u)
  if (PLUMB_FW_SIDE(0) > 0.0f)
    q_phi += PLUMB_FW_TWO_PI;
  else if (PLUMB_FW_SIDE(closing) <= 0.0f)
    q_phi -= PLUMB_FW_TWO_PI;
  while (b - a > 1) {
    const int mid = (a + b) / 2;
    if (PLUMB_FW_SIDE(mid) <= 0.0f)
      a = mid;
    else
      b = mid;
  }
#undef PLUMB_FW_SIDE
  /* The plane of the triangle between rungs a and a + 1, from rung a's lower end. */
  p = strip + a * PLUMB_FW_RUNG_FLOATS;
  return p[2] + p[6] * (q_phi - p[0]) + p[7] * (u - p[1]);
}

/* Column position of a grid query: columns m, m1 and the fraction between. */
typedef struct grid_col {
  int m, m1;
  float f;
} grid_col;

PLUMB_FW_NOINLINE static float lerp_col(const float* a, grid_col c) { return a[c.m] + c.f * (a[c.m1] - a[c.m]); }

/* The grid: bilinear in (u, phi), periodic in phi; below its first line the
 * rule through its first two lines; above its last line the last line held.
 * The region from the library's bounds at the columns, linear in phi. */
static float grid(const plumb_fw_table* t, float u, float phi, int* region) {
  const int j = t->cols;
  const float x = phi * (float)j * (1.0f / PLUMB_FW_TWO_PI);
  float y = (u - t->u_first) / t->u_step;
  const float* v = t->v;
  grid_col c;
  int k;
  float v0;
  c.m = (int)x;
  if (c.m >= j) c.m = j - 1;
  c.m1 = c.m + 1 == j ? 0 : c.m + 1;
  c.f = x - (float)c.m;
  *region = u < lerp_col(t->u_range, c)       ? PLUMB_FW_BELOW
            : u > lerp_col(t->u_range + j, c) ? PLUMB_FW_ABOVE
                                              : PLUMB_FW_INSIDE;
  if (y < 0.0f) {
    row_point p0, p1;
    p0.u = t->u_first;
    p0.v = lerp_col(v, c);
    p1.u = t->u_first + t->u_step;
    p1.v = lerp_col(v + j, c);
    return extrapolate_below(t->options.below, u, p0, p1);
  }
  k = t->rows - 2;
  if (y < (float)(k + 1)) /* else above the last line: held */
    k = (int)y;
  else
    y = (float)(k + 1);
  v += k * j;
  v0 = lerp_col(v, c);
  return v0 + (y - (float)k) * (lerp_col(v + j, c) - v0);
}

/* dphi at theta_rad > 0 and phi_rad in [0, 2 pi). */
static float evaluate(const plumb_fw_table* t, float theta_rad, float phi_rad, int* region) {
  const float u = logf(theta_rad);
  return t->method == PLUMB_FW_GRID ? grid(t, u, phi_rad, region) : triangulation(t, u, phi_rad, region);
}

/* Consistent eq. (3) (docs/conventions.md) with the field f (any scale), in deg [0, 360);
 * -1 when a = b = 0. */
static float azimuth_deg(const float f[3], float phi_rad, float theta_rad) {
  const float cp = cosf(phi_rad), sp = sinf(phi_rad);
  const float a = f[0] * cp - f[1] * sp;
  const float b = (f[0] * sp + f[1] * cp) * cosf(theta_rad) - f[2] * sinf(theta_rad);
  if (a == 0.0f && b == 0.0f) return -1.0f;
  return wrap_360(atan2f(-a, -b) * PLUMB_FW_DEG);
}

/* |v| into *length; 0 when v is zero or its squared length is not finite.
 * The readings are not normalised: eq. (1)-(3) are ratios of components
 * (atan2 of two linear forms), unchanged by the scale. */
static int length3(const float v[3], float* length) {
  const float n = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(finite_f(n) && n > 0.0f)) return 0;
  *length = n;
  return 1;
}

int plumb_fw_correct(const plumb_fw_table* t, const float g[3], const float b[3], plumb_fw_result* out) {
  static const plumb_fw_result zero = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0u};
  float inc_rad, inc_deg, tf_deg, tf_rad, dphi = 0.0f, tf_corr_deg;
  uint32_t flags = 0u, has;
  int region;
  if (!t || !g || !out) return PLUMB_FW_E_ARGUMENT;
  *out = zero;
  if (!length3(g, &out->g_total)) return PLUMB_FW_E_READING;
  if (!(b && length3(b, &out->b_total))) flags = PLUMB_FW_NO_MAGNETIC;
  inc_rad = atan2f(sqrtf(g[0] * g[0] + g[1] * g[1]), g[2]); /* eq. (2) */
  out->inc_deg = inc_deg = inc_rad * PLUMB_FW_DEG;
  if (g[0] == 0.0f && g[1] == 0.0f) { /* vertical: no toolface, nothing to correct */
    out->flags = flags | PLUMB_FW_VERTICAL;
    return PLUMB_FW_OK;
  }
  out->tf_deg = tf_deg = wrap_360(atan2f(g[0], g[1]) * PLUMB_FW_DEG); /* eq. (1) */
  tf_rad = tf_deg / PLUMB_FW_DEG; /* < 2 pi: the largest float below 360 deg gives 6.2831848 */

  /* Corrector::correct_reading */
  has = t->options.has;
  region = PLUMB_FW_ABOVE;
  if (!((has & PLUMB_FW_HAS_MAX_INC) && inc_deg > t->options.max_inc_deg)) dphi = evaluate(t, inc_rad, tf_rad, &region);
  if (region == PLUMB_FW_ABOVE) {
    dphi = 0.0f;
    flags |= PLUMB_FW_PASSED_THROUGH;
  } else {
    flags |= region == PLUMB_FW_INSIDE ? PLUMB_FW_CORRECTED : PLUMB_FW_EXTRAPOLATED;
  }
  out->dphi_deg = dphi;
  out->tf_corr_deg = tf_corr_deg = wrap_360(tf_deg + dphi);
  if ((has & PLUMB_FW_HAS_INC_LIM) && inc_deg < t->options.inc_lim_deg) flags |= PLUMB_FW_DEAD_ZONE;
  if ((has & PLUMB_FW_HAS_INC_MIN) && inc_deg < t->options.inc_min_deg) flags |= PLUMB_FW_BELOW_MIN;

  if (!(flags & PLUMB_FW_NO_MAGNETIC)) {
    const float azi = azimuth_deg(b, tf_rad, inc_rad), azi_corr = azimuth_deg(b, tf_corr_deg / PLUMB_FW_DEG, inc_rad);
    if (azi < 0.0f || azi_corr < 0.0f) {
      flags |= PLUMB_FW_NO_AZIMUTH;
    } else {
      out->azi_deg = azi;
      out->azi_corr_deg = azi_corr;
    }
  }
  out->flags = flags;
  return PLUMB_FW_OK;
}
