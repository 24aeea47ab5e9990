/* r2i2 fuzz harnesses — the contract every harness checks on every input.
 *
 * Each harness defines LLVMFuzzerTestOneInput. Built with clang and -DR2I2_FUZZ=ON it
 * is a libFuzzer fuzzer; built with any compiler it links with replay.c into a program
 * that runs every corpus file once (the `fuzz` label of the normal suite).
 *
 * The contract: a call succeeds (0) or fails with one of r2i2's negative codes and a
 * non-empty message; never a crash, a hang, a leak or a positive return. A breach
 * aborts, which libFuzzer and the replay program both report with the input. */
#ifndef R2I2_TESTS_FUZZ_H
#define R2I2_TESTS_FUZZ_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/error.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Abort unless rc is 0 or a documented r2i2 code carrying a message; clear the error. */
static inline void fuzz_expect(int rc, const char *what)
{
  if (rc > 0 || rc < R2I2_INTERRUPT) {
    fprintf(stderr, "fuzz: %s returned %d, not 0 or an r2i2 code\n", what, rc);
    abort();
  }
  if (rc < 0 && !r2i2_error_message()[0]) {
    fprintf(stderr, "fuzz: %s failed (%d) without a message\n", what, rc);
    abort();
  }
  r2i2_error_clear();
}

/* A NUL-terminated copy of the input (the parsers take C strings). */
static inline char *fuzz_string(const uint8_t *data, size_t size)
{
  char *s = malloc(size + 1);
  if (!s)
    abort();
  for (size_t i = 0; i < size; ++i)
    s[i] = (char)data[i];
  s[size] = '\0';
  return s;
}

#endif
