/* tests/firmware_header_table.c - the table header written at build time by
 * `plumb export --format c-header` (tests/CMakeLists.txt), embedded exactly as
 * firmware embeds it (docs/firmware.md). Compiled as C99 with -pedantic
 * -Werror, which proves the header is valid C; test_firmware.cpp calls these
 * functions. */
#include "firmware_header_table.h"

#include "plumb_model.h"   /* the same table, exported with --grid-method model */
#include "plumb_outside.h" /* another sensor's table, --grid-method model (tests/CMakeLists.txt) */
#include "plumb_table.h"

const plumb_fw_table* fw_header_triangulation(void) { return &plumb_table_triangulation; }
const plumb_fw_table* fw_header_grid(void) { return &plumb_table_grid; }
const plumb_fw_table* fw_header_model(void) { return &plumb_model_grid; }
const plumb_fw_table* fw_header_model_triangulation(void) { return &plumb_model_triangulation; }
const plumb_fw_table* fw_header_outside_model(void) { return &plumb_outside_grid; }
const plumb_fw_table* fw_header_outside_triangulation(void) { return &plumb_outside_triangulation; }
const char* fw_header_sensor_id(void) { return PLUMB_TABLE_SENSOR_ID; }
const char* fw_header_table_sha256(void) { return PLUMB_TABLE_TABLE_SHA256; }
int fw_header_schema_version(void) { return PLUMB_TABLE_TABLE_SCHEMA_VERSION; }
