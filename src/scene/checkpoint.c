#include "scene/checkpoint.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

static const char MAGIC[8] = {'R', '2', 'I', '2', 'C', 'K', 'P', 'T'};

typedef struct {
  char magic[8];
  uint32_t version, header_size;
  uint64_t case_hash, mesh_hash;
  int32_t nnodes, ntri;
  uint64_t body_len, body_sum;
} ckpt_header;

uint64_t r2i2_fnv(uint64_t h, const void *data, size_t n)
{
  const unsigned char *p = data;
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

int r2i2_ckpt_put(r2i2_ckpt_out *o, const void *data, size_t n)
{
  if (o->len + n > o->cap) {
    size_t cap = o->cap ? o->cap : 4096;
    while (cap < o->len + n)
      cap *= 2;
    unsigned char *g = realloc(o->p, cap);
    R2I2_CHECK(g, R2I2_MEMORY, "out of memory writing a checkpoint (%zu bytes)", cap);
    o->p = g;
    o->cap = cap;
  }
  if (n)
    memcpy(o->p + o->len, data, n);
  o->len += n;
  return 0;
}

int r2i2_ckpt_put_i64(r2i2_ckpt_out *o, int64_t v) { return r2i2_ckpt_put(o, &v, sizeof v); }
int r2i2_ckpt_put_f64(r2i2_ckpt_out *o, double v) { return r2i2_ckpt_put(o, &v, sizeof v); }

int r2i2_ckpt_put_doubles(r2i2_ckpt_out *o, const double *v, size_t n)
{
  R2I2_CALL(r2i2_ckpt_put_i64(o, (int64_t)n));
  return r2i2_ckpt_put(o, v, n * sizeof(double));
}

void r2i2_ckpt_out_free(r2i2_ckpt_out *o)
{
  free(o->p);
  *o = (r2i2_ckpt_out){0};
}

int r2i2_ckpt_get(r2i2_ckpt_in *in, void *data, size_t n, const char *what)
{
  R2I2_CHECK(n <= in->len - in->pos, R2I2_CASE,
             "checkpoint '%s': it ends inside %s (%zu bytes wanted at byte %zu of %zu): the file is damaged or of "
             "another build of r2i2",
             in->file, what, n, in->pos, in->len);
  memcpy(data, in->p + in->pos, n);
  in->pos += n;
  return 0;
}

int r2i2_ckpt_get_i64(r2i2_ckpt_in *in, int64_t *v, const char *what) { return r2i2_ckpt_get(in, v, sizeof *v, what); }
int r2i2_ckpt_get_f64(r2i2_ckpt_in *in, double *v, const char *what) { return r2i2_ckpt_get(in, v, sizeof *v, what); }

int r2i2_ckpt_get_doubles(r2i2_ckpt_in *in, double *v, size_t n, const char *what)
{
  int64_t c = 0;
  R2I2_CALL(r2i2_ckpt_get_i64(in, &c, what));
  R2I2_CHECK(c == (int64_t)n, R2I2_CASE, "checkpoint '%s': %s has %lld values, this run has %zu: the checkpoint is of "
                                         "another case or mesh",
             in->file, what, (long long)c, n);
  return r2i2_ckpt_get(in, v, n * sizeof(double), what);
}

int r2i2_ckpt_write_raw(const char *file, const unsigned char *raw, size_t n)
{
  char tmp[1300];
  snprintf(tmp, sizeof tmp, "%s.tmp", file);
  FILE *fp = fopen(tmp, "wb");
  R2I2_CHECK(fp, R2I2_IO, "cannot write the checkpoint '%s': %s", tmp, strerror(errno));
  int ok = fwrite(raw, 1, n, fp) == n;
  ok = fflush(fp) == 0 && ok;
  ok = fclose(fp) == 0 && ok;
  if (!ok) {
    remove(tmp);
    R2I2_FAIL(R2I2_IO, "cannot write the checkpoint '%s': %s", tmp, strerror(errno));
  }
  R2I2_CHECK(rename(tmp, file) == 0, R2I2_IO, "cannot rename '%s' to '%s': %s", tmp, file, strerror(errno));
  return 0;
}

int r2i2_ckpt_write_file(const char *file, const r2i2_ckpt_id *id, const r2i2_ckpt_out *body)
{
  ckpt_header h;
  memset(&h, 0, sizeof h);
  memcpy(h.magic, MAGIC, sizeof MAGIC);
  h.version = R2I2_CKPT_VERSION;
  h.header_size = (uint32_t)sizeof h;
  h.case_hash = id->case_hash;
  h.mesh_hash = id->mesh_hash;
  h.nnodes = id->nnodes;
  h.ntri = id->ntri;
  h.body_len = body->len;
  h.body_sum = r2i2_fnv(R2I2_FNV_SEED, body->p, body->len);
  size_t n = sizeof h + body->len;
  unsigned char *raw = malloc(n);
  R2I2_CHECK(raw, R2I2_MEMORY, "out of memory writing the checkpoint '%s' (%zu bytes)", file, n);
  memcpy(raw, &h, sizeof h);
  if (body->len)
    memcpy(raw + sizeof h, body->p, body->len);
  int rc = r2i2_ckpt_write_raw(file, raw, n);
  free(raw);
  return rc;
}

int r2i2_ckpt_read_file(const char *file, r2i2_ckpt_id *got, unsigned char **raw, size_t *rawlen, r2i2_ckpt_in *in)
{
  *raw = NULL;
  FILE *fp = fopen(file, "rb");
  R2I2_CHECK(fp, R2I2_MISSING, "no checkpoint to restart from: cannot open '%s': %s", file, strerror(errno));
  int rc = 0;
  unsigned char *buf = NULL;
  long size = -1;
  if (fseek(fp, 0, SEEK_END) == 0)
    size = ftell(fp);
  R2I2_CHECK_GOTO(rc, done, size >= 0 && fseek(fp, 0, SEEK_SET) == 0, R2I2_IO, "cannot read the checkpoint '%s'",
                  file);
  buf = malloc((size_t)size + 1);
  R2I2_CHECK_GOTO(rc, done, buf, R2I2_MEMORY, "out of memory reading the checkpoint '%s' (%ld bytes)", file, size);
  R2I2_CHECK_GOTO(rc, done, fread(buf, 1, (size_t)size, fp) == (size_t)size, R2I2_IO,
                  "cannot read the checkpoint '%s'", file);
  ckpt_header h;
  R2I2_CHECK_GOTO(rc, done, (size_t)size >= sizeof h, R2I2_CASE,
                  "'%s' is not an r2i2 checkpoint: %ld bytes, shorter than the %zu-byte header", file, size,
                  sizeof h);
  memcpy(&h, buf, sizeof h);
  R2I2_CHECK_GOTO(rc, done, memcmp(h.magic, MAGIC, sizeof MAGIC) == 0, R2I2_CASE,
                  "'%s' is not an r2i2 checkpoint (it does not start with R2I2CKPT)", file);
  R2I2_CHECK_GOTO(rc, done, h.version == R2I2_CKPT_VERSION && h.header_size == sizeof h, R2I2_CASE,
                  "checkpoint '%s' has format version %u, this r2i2 reads version %u: restart with the r2i2 that "
                  "wrote it, or run the case from its start",
                  file, h.version, R2I2_CKPT_VERSION);
  R2I2_CHECK_GOTO(rc, done, h.body_len == (uint64_t)size - sizeof h, R2I2_CASE,
                  "checkpoint '%s' is truncated or damaged: its header announces %llu bytes of data, the file has %zu",
                  file, (unsigned long long)h.body_len, (size_t)size - sizeof h);
  R2I2_CHECK_GOTO(rc, done, r2i2_fnv(R2I2_FNV_SEED, buf + sizeof h, h.body_len) == h.body_sum, R2I2_CASE,
                  "checkpoint '%s' is damaged: its checksum does not match its data", file);
  got->case_hash = h.case_hash;
  got->mesh_hash = h.mesh_hash;
  got->nnodes = h.nnodes;
  got->ntri = h.ntri;
  *in = (r2i2_ckpt_in){buf + sizeof h, h.body_len, 0, file};
  *raw = buf;
  *rawlen = (size_t)size;
  buf = NULL;
done:
  free(buf);
  fclose(fp);
  return rc;
}
