/* Entry point of the Cortex-M4F size probe (test firmware_cortex_m4f): one
 * check and one correction with a caller's table, linked with --gc-sections
 * against newlib's libm, so that arm-none-eabi-size reports what the
 * corrector costs in flash on the target, libm included. */
#include "plumb_fw.h"

int plumb_fw_size_probe(const plumb_fw_table* t, const float g[3], const float b[3], plumb_fw_result* out);

int plumb_fw_size_probe(const plumb_fw_table* t, const float g[3], const float b[3], plumb_fw_result* out) {
  const int rc = plumb_fw_check(t);
  if (rc != PLUMB_FW_OK) return rc;
  return plumb_fw_correct(t, g, b, out);
}
