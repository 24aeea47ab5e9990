#include "scene/meshcache.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"

int r2i2_mesh_bytes_put(r2i2_ckpt_out *o, const r2i2_mesh *m)
{
  int64_t head[5] = {m->nnodes, m->ntri, m->nelec, m->nelec ? m->elec_ptr[m->nelec] : 0, m->nedges};
  R2I2_CALL(r2i2_ckpt_put(o, head, sizeof head));
  double q[3] = {m->min_angle, m->h_min, m->h_max};
  R2I2_CALL(r2i2_ckpt_put(o, q, sizeof q));
  R2I2_CALL(r2i2_ckpt_put(o, m->xy, 2 * (size_t)m->nnodes * sizeof(double)));
  R2I2_CALL(r2i2_ckpt_put(o, m->tri, 3 * (size_t)m->ntri * sizeof(int)));
  R2I2_CALL(r2i2_ckpt_put(o, m->region, (size_t)m->ntri * sizeof(unsigned)));
  R2I2_CALL(r2i2_ckpt_put(o, m->heater_top, (size_t)m->ntri * sizeof(int)));
  R2I2_CALL(r2i2_ckpt_put(o, m->heater_bottom, (size_t)m->ntri * sizeof(int)));
  R2I2_CALL(r2i2_ckpt_put(o, m->seal, (size_t)m->ntri * sizeof(int)));
  if (m->elec_ptr)
    R2I2_CALL(r2i2_ckpt_put(o, m->elec_ptr, (size_t)(m->nelec + 1) * sizeof(int)));
  R2I2_CALL(r2i2_ckpt_put(o, m->elec_nodes, (size_t)head[3] * sizeof(int)));
  R2I2_CALL(r2i2_ckpt_put(o, m->elec_heater, (size_t)m->nelec * sizeof(int)));
  return r2i2_ckpt_put(o, m->edges, 2 * (size_t)m->nedges * sizeof(int));
}

static int mesh_get_array(r2i2_ckpt_in *in, void **p, size_t n, const char *what)
{
  *p = malloc(n ? n : 1);
  R2I2_CHECK(*p, R2I2_MEMORY, "cannot allocate the mesh's %s (%zu bytes)", what, n);
  return r2i2_ckpt_get(in, *p, n, what);
}

int r2i2_mesh_bytes_get(r2i2_ckpt_in *in, r2i2_mesh **out)
{
  int64_t head[5];
  double q[3];
  R2I2_CALL(r2i2_ckpt_get(in, head, sizeof head, "the mesh sizes"));
  R2I2_CALL(r2i2_ckpt_get(in, q, sizeof q, "the mesh quality"));
  R2I2_CHECK(head[0] > 0 && head[1] > 0 && head[2] >= 0 && head[3] >= 0 && head[4] >= 0 && head[0] < INT32_MAX &&
                 head[1] < INT32_MAX && head[3] < INT32_MAX && head[4] < INT32_MAX,
             R2I2_INTERNAL, "%s: a bad mesh header", in->file);
  r2i2_mesh *m = calloc(1, sizeof *m);
  R2I2_CHECK(m, R2I2_MEMORY, "cannot allocate a mesh");
  m->nnodes = (int)head[0];
  m->ntri = (int)head[1];
  m->nelec = (int)head[2];
  m->nedges = (int)head[4];
  m->min_angle = q[0];
  m->h_min = q[1];
  m->h_max = q[2];
  size_t nt = (size_t)m->ntri;
  int rc = 0;
  R2I2_CALL_GOTO(rc, fail, mesh_get_array(in, (void **)&m->xy, 2 * (size_t)m->nnodes * sizeof(double), "nodes"));
  R2I2_CALL_GOTO(rc, fail, mesh_get_array(in, (void **)&m->tri, 3 * nt * sizeof(int), "triangles"));
  R2I2_CALL_GOTO(rc, fail, mesh_get_array(in, (void **)&m->region, nt * sizeof(unsigned), "regions"));
  R2I2_CALL_GOTO(rc, fail, mesh_get_array(in, (void **)&m->heater_top, nt * sizeof(int), "heater tags"));
  R2I2_CALL_GOTO(rc, fail, mesh_get_array(in, (void **)&m->heater_bottom, nt * sizeof(int), "heater tags"));
  R2I2_CALL_GOTO(rc, fail, mesh_get_array(in, (void **)&m->seal, nt * sizeof(int), "seal tags"));
  R2I2_CALL_GOTO(rc, fail, mesh_get_array(in, (void **)&m->elec_ptr, (size_t)(m->nelec + 1) * sizeof(int),
                                          "electrodes"));
  if (m->nelec == 0)
    m->elec_ptr[0] = 0;
  R2I2_CALL_GOTO(rc, fail, mesh_get_array(in, (void **)&m->elec_nodes, (size_t)head[3] * sizeof(int), "electrodes"));
  R2I2_CALL_GOTO(rc, fail, mesh_get_array(in, (void **)&m->elec_heater, (size_t)m->nelec * sizeof(int), "electrodes"));
  R2I2_CALL_GOTO(rc, fail, mesh_get_array(in, (void **)&m->edges, 2 * (size_t)m->nedges * sizeof(int), "edges"));
  /* indices in range: a damaged file must not become a mesh that reads out of bounds */
  int bad = 0;
  for (size_t k = 0; k < 3 * nt; ++k)
    bad |= m->tri[k] < 0 || m->tri[k] >= m->nnodes;
  for (int k = 0; k < 2 * m->nedges; ++k)
    bad |= m->edges[k] < 0 || m->edges[k] >= m->nnodes;
  for (int64_t k = 0; k < head[3]; ++k)
    bad |= m->elec_nodes[k] < 0 || m->elec_nodes[k] >= m->nnodes;
  for (int e = 0; e <= m->nelec; ++e)
    bad |= m->elec_ptr[e] < 0 || m->elec_ptr[e] > head[3] || (e > 0 && m->elec_ptr[e] < m->elec_ptr[e - 1]);
  R2I2_CHECK_GOTO(rc, fail, !bad, R2I2_INTERNAL, "%s: a mesh index out of range", in->file);
  *out = m;
  return 0;
fail:
  r2i2_mesh_destroy(&m);
  return rc;
}

/* ---------------------------------------------------------------- the inputs of a mesh */

static int put_str(r2i2_ckpt_out *o, const char *s)
{
  R2I2_CALL(r2i2_ckpt_put_i64(o, (int64_t)strlen(s)));
  return r2i2_ckpt_put(o, s, strlen(s));
}

static int put_points(r2i2_ckpt_out *o, int n, const r2i2_point *p)
{
  R2I2_CALL(r2i2_ckpt_put_i64(o, n));
  return n > 0 ? r2i2_ckpt_put(o, p, (size_t)n * sizeof *p) : 0;
}

static int put_region(r2i2_ckpt_out *o, const r2i2_region *g)
{
  R2I2_CALL(r2i2_ckpt_put_i64(o, g->n));
  for (int k = 0; k < g->n; ++k) {
    const r2i2_polygon *p = &g->polys[k];
    R2I2_CALL(put_points(o, p->outer.n, p->outer.pts));
    R2I2_CALL(r2i2_ckpt_put_i64(o, p->nholes));
    for (int h = 0; h < p->nholes; ++h)
      R2I2_CALL(put_points(o, p->holes[h].n, p->holes[h].pts));
  }
  return 0;
}

/* Everything r2i2_mesh_generate reads (min_angle_warn only words a warning), and what
 * made the mesher: gmsh's version and the executable (its size and modification time, so
 * that a rebuilt r2i2 meshes afresh). */
static int put_inputs(r2i2_ckpt_out *o, const r2i2_layout *L, const r2i2_mesh_opts *mo)
{
  R2I2_CALL(put_str(o, "r2i2 mesh inputs 1"));
  struct stat st;
  int64_t exe[3] = {0, 0, 0};
  if (stat("/proc/self/exe", &st) == 0) {
    exe[0] = (int64_t)st.st_size;
    exe[1] = (int64_t)st.st_mtim.tv_sec;
    exe[2] = (int64_t)st.st_mtim.tv_nsec;
  }
  R2I2_CALL(r2i2_ckpt_put(o, exe, sizeof exe));
  R2I2_CALL(put_str(o, r2i2_mesh_gmsh_version()));
  double sizes[3] = {mo->size_max, mo->size_min, mo->grading};
  int64_t flags[4] = {mo->optimize, mo->threads, mo->algorithm, mo->nboxes};
  R2I2_CALL(r2i2_ckpt_put(o, sizes, sizeof sizes));
  R2I2_CALL(r2i2_ckpt_put(o, flags, sizeof flags));
  for (int b = 0; b < mo->nboxes; ++b) {
    const r2i2_mesh_box *x = &mo->boxes[b];
    double v[5] = {x->x0, x->y0, x->x1, x->y1, x->size};
    R2I2_CALL(r2i2_ckpt_put(o, v, sizeof v));
  }
  R2I2_CALL(put_region(o, &L->outline));
  R2I2_CALL(r2i2_ckpt_put_f64(o, L->perimeter_width));
  R2I2_CALL(put_region(o, &L->perimeter));
  R2I2_CALL(r2i2_ckpt_put_i64(o, L->nheaters));
  for (int h = 0; h < L->nheaters; ++h) {
    const r2i2_heater *H = &L->heaters[h];
    R2I2_CALL(put_str(o, H->name));
    R2I2_CALL(r2i2_ckpt_put_i64(o, H->side));
    R2I2_CALL(put_region(o, &H->shape));
    R2I2_CALL(r2i2_ckpt_put_i64(o, H->nelectrodes));
    for (int e = 0; e < H->nelectrodes; ++e) {
      const r2i2_electrode *E = &H->electrodes[e];
      R2I2_CALL(put_str(o, E->name));
      int64_t ke[2] = {E->kind, E->terminal};
      R2I2_CALL(r2i2_ckpt_put(o, ke, sizeof ke));
      R2I2_CALL(put_points(o, 1, &E->a));
      R2I2_CALL(put_points(o, 1, &E->b));
      R2I2_CALL(put_region(o, &E->pad));
    }
    R2I2_CALL(put_points(o, H->centreline.n, H->centreline.pts));
    R2I2_CALL(r2i2_ckpt_put_i64(o, H->centreline_closed));
    R2I2_CALL(r2i2_ckpt_put_f64(o, H->trace_width));
  }
  R2I2_CALL(r2i2_ckpt_put_i64(o, L->nseals));
  for (int k = 0; k < L->nseals; ++k) {
    R2I2_CALL(put_str(o, L->seals[k].name));
    R2I2_CALL(put_region(o, &L->seals[k].shape));
  }
  R2I2_CALL(r2i2_ckpt_put_i64(o, L->has_inlet));
  R2I2_CALL(put_points(o, 1, &L->inlet));
  return r2i2_ckpt_put_f64(o, L->inlet_width);
}

/* ---------------------------------------------------------------- the cache folder */

static const char MAGIC[8] = {'R', '2', 'I', '2', 'M', 'C', '0', '1'};

/* FNV-1a 64 of the inputs: the file's name (the file holds the inputs themselves, so a
 * collision of names is a miss, never a wrong mesh). */
static void cache_file(const char *dir, const r2i2_ckpt_out *key, char *file, size_t n)
{
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < key->len; ++i)
    h = (h ^ key->p[i]) * 1099511628211ull;
  snprintf(file, n, "%s/mesh-%016llx.r2m", dir, (unsigned long long)h);
}

void r2i2_mesh_cache_find(const char *dir, const r2i2_layout *L, const r2i2_mesh_opts *o, r2i2_mesh **out,
                          char *file, size_t nfile)
{
  *out = NULL;
  r2i2_ckpt_out key = {0};
  unsigned char *buf = NULL;
  FILE *f = NULL;
  if (put_inputs(&key, L, o) < 0)
    goto miss;
  cache_file(dir, &key, file, nfile);
  f = fopen(file, "rb");
  if (!f)
    goto miss;
  struct stat st;
  if (fstat(fileno(f), &st) != 0 || st.st_size < (off_t)(sizeof MAGIC + 2 * sizeof(int64_t)))
    goto miss;
  size_t len = (size_t)st.st_size;
  buf = malloc(len);
  if (!buf || fread(buf, 1, len, f) != len)
    goto miss;
  r2i2_ckpt_in in = {buf, len, 0, file};
  char magic[sizeof MAGIC];
  int64_t klen = 0;
  if (r2i2_ckpt_get(&in, magic, sizeof magic, "the magic") < 0 || memcmp(magic, MAGIC, sizeof MAGIC) != 0 ||
      r2i2_ckpt_get_i64(&in, &klen, "the inputs") < 0 || klen != (int64_t)key.len ||
      len - in.pos < key.len || memcmp(buf + in.pos, key.p, key.len) != 0)
    goto miss;
  in.pos += key.len;
  if (r2i2_mesh_bytes_get(&in, out) < 0 || in.pos != len)
    r2i2_mesh_destroy(out);
miss:
  r2i2_error_clear(); /* whatever failed here, the caller meshes */
  if (f)
    fclose(f);
  free(buf);
  r2i2_ckpt_out_free(&key);
}

int r2i2_mesh_cache_store(const char *dir, const r2i2_layout *L, const r2i2_mesh_opts *o, const r2i2_mesh *m)
{
  r2i2_ckpt_out key = {0}, body = {0};
  char file[4200], tmp[4300];
  FILE *f = NULL;
  int rc = 0;
  R2I2_CHECK(mkdir(dir, 0777) == 0 || errno == EEXIST, R2I2_IO, "cannot create the mesh cache folder '%s': %s",
             dir, strerror(errno));
  R2I2_CALL_GOTO(rc, done, put_inputs(&key, L, o));
  R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put(&body, MAGIC, sizeof MAGIC));
  R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put_i64(&body, (int64_t)key.len));
  R2I2_CALL_GOTO(rc, done, r2i2_ckpt_put(&body, key.p, key.len));
  R2I2_CALL_GOTO(rc, done, r2i2_mesh_bytes_put(&body, m));
  cache_file(dir, &key, file, sizeof file);
  snprintf(tmp, sizeof tmp, "%s.%ld.tmp", file, (long)getpid());
  f = fopen(tmp, "wb");
  R2I2_CHECK_GOTO(rc, done, f, R2I2_IO, "cannot write the mesh cache file '%s': %s", tmp, strerror(errno));
  int ok = fwrite(body.p, 1, body.len, f) == body.len;
  ok = fclose(f) == 0 && ok;
  f = NULL;
  R2I2_CHECK_GOTO(rc, done, ok && rename(tmp, file) == 0, R2I2_IO, "cannot write the mesh cache file '%s': %s",
                  file, strerror(errno));
done:
  if (rc < 0)
    unlink(tmp);
  r2i2_ckpt_out_free(&key);
  r2i2_ckpt_out_free(&body);
  return rc;
}
