/* Private to src/case: the readers of each case section. */
#ifndef R2I2_CASE_PRIVATE_H
#define R2I2_CASE_PRIVATE_H

#include "case/case.h"
#include "case/reader.h"

int r2i2_case_read_geometry(r2i2_reader *rd, r2i2_node *geo, const char *case_dir, r2i2_log *log,
                            r2i2_layout *L);

#endif
