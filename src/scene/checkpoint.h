/* r2i2 — checkpoint files: a versioned binary with a header that names the case and the
 * mesh it belongs to, and a checksum over its body (docs/robustness.md, "Checkpoint and
 * restart"). Written to FILE.tmp and renamed, so a reader never sees half a file.
 *
 *   header  "R2I2CKPT", u32 format version, u32 header size, u64 case hash, u64 mesh
 *           hash, i32 nodes, i32 triangles, u64 body length, u64 body checksum (FNV-1a)
 *   body    what the scene and each physics put, in order (little-endian host data:
 *           a checkpoint is read on the machine that wrote it)
 *
 * The scene fills the body with r2i2_ckpt_put*; physics with their checkpoint_write
 * hook; readers take it back with r2i2_ckpt_get*, which fail (never overrun) on a short
 * or inconsistent body. */
#ifndef R2I2_SCENE_CHECKPOINT_H
#define R2I2_SCENE_CHECKPOINT_H

#include <stddef.h>
#include <stdint.h>

#define R2I2_CKPT_VERSION 6u /* 2: membrane load increment in the state; 3: release times, membrane rebuild counters;
                              4: the electrothermal state at its last sample; 5: the seal width's bonded and fused
                              profiles beside the set one; 6: every formation and release of the seal */

typedef struct {
  unsigned char *p;
  size_t len, cap;
} r2i2_ckpt_out;

typedef struct {
  const unsigned char *p;
  size_t len, pos;
  const char *file;      /* for messages */
} r2i2_ckpt_in;

typedef struct {
  uint64_t case_hash, mesh_hash;
  int32_t nnodes, ntri;
} r2i2_ckpt_id;

/* FNV-1a 64 over n bytes, continuing from h (start with R2I2_FNV_SEED). */
#define R2I2_FNV_SEED 1469598103934665603ull
uint64_t r2i2_fnv(uint64_t h, const void *data, size_t n);

int r2i2_ckpt_put(r2i2_ckpt_out *o, const void *data, size_t n);
int r2i2_ckpt_put_i64(r2i2_ckpt_out *o, int64_t v);
int r2i2_ckpt_put_f64(r2i2_ckpt_out *o, double v);
/* A count and n doubles. */
int r2i2_ckpt_put_doubles(r2i2_ckpt_out *o, const double *v, size_t n);
void r2i2_ckpt_out_free(r2i2_ckpt_out *o);

int r2i2_ckpt_get(r2i2_ckpt_in *in, void *data, size_t n, const char *what);
int r2i2_ckpt_get_i64(r2i2_ckpt_in *in, int64_t *v, const char *what);
int r2i2_ckpt_get_f64(r2i2_ckpt_in *in, double *v, const char *what);
/* Exactly n doubles (a different count is refused naming what). */
int r2i2_ckpt_get_doubles(r2i2_ckpt_in *in, double *v, size_t n, const char *what);

/* Header + body to file (via file.tmp and a rename). */
int r2i2_ckpt_write_file(const char *file, const r2i2_ckpt_id *id, const r2i2_ckpt_out *body);
/* Read file whole and check magic, version and checksum; *got is its header. *raw gets
 * the whole file (to copy it), in->p points into it. R2I2_MISSING if there is no file,
 * R2I2_CASE if it is not a sound checkpoint of this format. */
int r2i2_ckpt_read_file(const char *file, r2i2_ckpt_id *got, unsigned char **raw, size_t *rawlen,
                        r2i2_ckpt_in *in);
/* Copy raw bytes to file atomically. */
int r2i2_ckpt_write_raw(const char *file, const unsigned char *raw, size_t n);

#endif
