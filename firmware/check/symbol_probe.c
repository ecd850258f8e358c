/* A deliberate violation for the test firmware_symbols_catch_malloc: the
 * symbol check of firmware/check/check_symbols.cmake must refuse it. */
#include <stdio.h>
#include <stdlib.h>

int plumb_fw_symbol_probe(int n) {
  char* p = (char*)malloc((size_t)n + 1u);
  int r;
  if (!p) return -1;
  p[0] = '\0';
  r = printf("%d%s\n", n, p); /* p escapes: no compiler may elide the malloc */
  free(p);
  return r;
}
