/* tests/firmware_header_table.h - accessors of the exported table header
 * compiled as C (tests/firmware_header_table.c). */
#ifndef PLUMB_TESTS_FIRMWARE_HEADER_TABLE_H
#define PLUMB_TESTS_FIRMWARE_HEADER_TABLE_H

#include "plumb_fw.h"

#ifdef __cplusplus
extern "C" {
#endif

const plumb_fw_table* fw_header_triangulation(void);
const plumb_fw_table* fw_header_grid(void);
const plumb_fw_table* fw_header_model(void); /* plumb export --grid-method model: PLUMB_FW_MODEL */
const plumb_fw_table* fw_header_model_triangulation(void);
const plumb_fw_table* fw_header_outside_model(void); /* the outside_model sensor's table, PLUMB_FW_MODEL */
const plumb_fw_table* fw_header_outside_triangulation(void);
const char* fw_header_sensor_id(void);
const char* fw_header_table_sha256(void);
int fw_header_schema_version(void);

#ifdef __cplusplus
}
#endif

#endif
