/* r2i2 — the results folder, replaced only by a run that finished.
 *
 * Folders inside CASE:
 *   results.partial/   what the running job writes (never a previous success: a stale
 *                      one left by a killed run is removed by open())
 *   results/           the last successful run, touched only by commit()
 *   results.previous/  exists only for the instant between commit()'s two renames
 *   results.failed/    what the last failed run wrote, with INCOMPLETE saying why;
 *                      removed by the next successful commit()
 * A file or link under any of these names is refused, never replaced. */
#define _XOPEN_SOURCE 700 /* nftw */

#include "io/results.h"

#include <errno.h>
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"

struct r2i2_results {
  char *partial;   /* CASE/results.partial */
  char *final;     /* CASE/results */
  char *previous;  /* CASE/results.previous */
  char *failed;    /* CASE/results.failed */
};

static char *join_path(const char *dir, const char *name)
{
  size_t n = strlen(dir) + strlen(name) + 2;
  char *p = malloc(n);
  if (p)
    snprintf(p, n, "%s/%s", dir, name);
  return p;
}

static int path_exists(const char *path)
{
  struct stat st;
  return lstat(path, &st) == 0;
}

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
  (void)st;
  (void)ftw;
  int rc = (flag == FTW_DP) ? rmdir(path) : unlink(path);
  return rc == 0 ? 0 : errno;
}

/* Remove a folder and everything below it; a missing folder is not an error. */
static int remove_tree(const char *path)
{
  if (!path_exists(path))
    return 0;
  int err = nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
  if (err == -1)
    err = errno;
  R2I2_CHECK(err == 0, R2I2_IO, "cannot remove the folder '%s': %s", path, strerror(err));
  return 0;
}

static int rename_dir(const char *from, const char *to)
{
  R2I2_CHECK(rename(from, to) == 0, R2I2_IO, "cannot rename '%s' to '%s': %s", from, to,
             strerror(errno));
  return 0;
}

static void results_free(r2i2_results *res)
{
  if (!res)
    return;
  free(res->partial);
  free(res->final);
  free(res->previous);
  free(res->failed);
  free(res);
}

/* A commit interrupted between its two renames leaves results.previous/ and no
 * results/: the previous folder is then the last success and is put back. When both
 * exist, the commit finished its renames and only the clean-up was lost. */
static int recover_interrupted_commit(const r2i2_results *res)
{
  if (!path_exists(res->previous))
    return 0;
  if (path_exists(res->final))
    R2I2_CALL(remove_tree(res->previous));
  else
    R2I2_CALL(rename_dir(res->previous, res->final));
  return 0;
}

int r2i2_results_open(const char *case_dir, r2i2_results **res)
{
  return r2i2_results_open_named(case_dir, "results", res);
}

static char *join_suffix(const char *dir, const char *name, const char *suffix)
{
  size_t n = strlen(dir) + strlen(name) + strlen(suffix) + 2;
  char *p = malloc(n);
  if (p)
    snprintf(p, n, "%s/%s%s", dir, name, suffix);
  return p;
}

int r2i2_results_open_named(const char *case_dir, const char *name, r2i2_results **res)
{
  R2I2_CHECK(res, R2I2_INTERNAL, "r2i2_results_open: res is NULL");
  *res = NULL;
  R2I2_CHECK(case_dir && case_dir[0], R2I2_USAGE, "results: the case folder name is empty");
  R2I2_CHECK(name && name[0] && !strchr(name, '/'), R2I2_INTERNAL, "results: bad folder name");
  struct stat st;
  R2I2_CHECK(stat(case_dir, &st) == 0, R2I2_MISSING, "cannot use the case folder '%s': %s",
             case_dir, strerror(errno));
  R2I2_CHECK(S_ISDIR(st.st_mode), R2I2_MISSING, "the case folder '%s' is not a folder",
             case_dir);

  r2i2_results *r = calloc(1, sizeof *r);
  R2I2_CHECK(r, R2I2_MEMORY, "out of memory opening the results of '%s'", case_dir);
  r->partial = join_suffix(case_dir, name, ".partial");
  r->final = join_suffix(case_dir, name, "");
  r->previous = join_suffix(case_dir, name, ".previous");
  r->failed = join_suffix(case_dir, name, ".failed");
  int rc = 0;
  R2I2_CHECK_GOTO(rc, fail, r->partial && r->final && r->previous && r->failed, R2I2_MEMORY,
                  "out of memory opening the results of '%s'", case_dir);
  /* a file (or a link) where a results folder goes is the user's, not ours to replace */
  const char *const dirs[] = {r->final, r->failed, r->previous, r->partial};
  for (int i = 0; i < 4; ++i)
    R2I2_CHECK_GOTO(rc, fail, lstat(dirs[i], &st) != 0 || S_ISDIR(st.st_mode), R2I2_IO,
                    "'%s' is not a folder (a file or a link where r2i2 keeps its results): move it "
                    "away, r2i2 does not replace it",
                    dirs[i]);
  R2I2_CALL_GOTO(rc, fail, recover_interrupted_commit(r));
  R2I2_CALL_GOTO(rc, fail, remove_tree(r->partial));
  R2I2_CHECK_GOTO(rc, fail, mkdir(r->partial, 0777) == 0, R2I2_IO,
                  "cannot create the results folder '%s': %s", r->partial, strerror(errno));
  *res = r;
  return 0;
fail:
  results_free(r);
  return rc;
}

const char *r2i2_results_path(const r2i2_results *res, const char *name, char *buf, size_t n)
{
  if (!buf || n == 0)
    return buf;
  buf[0] = '\0';
  if (!res || !name)
    return buf;
  int len = snprintf(buf, n, "%s/%s", res->partial, name);
  if (len < 0 || (size_t)len >= n)
    buf[0] = '\0'; /* a truncated path would name the wrong file: give none */
  return buf;
}

const char *r2i2_results_final_dir(const r2i2_results *res)
{
  return res ? res->final : "";
}

int r2i2_results_commit(r2i2_results **res)
{
  R2I2_CHECK(res && *res, R2I2_INTERNAL, "r2i2_results_commit: no open results");
  r2i2_results *r = *res;
  *res = NULL;
  int rc = 0;
  R2I2_CALL_GOTO(rc, done, remove_tree(r->previous));
  if (path_exists(r->final))
    R2I2_CALL_GOTO(rc, done, rename_dir(r->final, r->previous));
  R2I2_CALL_GOTO(rc, done, rename_dir(r->partial, r->final));
  R2I2_CALL_GOTO(rc, done, remove_tree(r->previous));
  /* what an earlier failed or interrupted run kept is stale beside a success (a restart
   * read its checkpoint at the start and copied it) */
  R2I2_CALL_GOTO(rc, done, remove_tree(r->failed));
done:
  results_free(r);
  return rc;
}

static int write_incomplete(const char *dir, const char *reason)
{
  char *path = join_path(dir, "INCOMPLETE");
  R2I2_CHECK(path, R2I2_MEMORY, "out of memory writing INCOMPLETE in '%s'", dir);
  int rc = 0;
  FILE *fp = fopen(path, "w");
  R2I2_CHECK_GOTO(rc, done, fp, R2I2_IO, "cannot write '%s': %s", path, strerror(errno));
  fprintf(fp, "This run did not finish; these files are what it wrote before it stopped.\n"
              "reason: %s\n",
          reason && reason[0] ? reason : "not given");
  int bad = ferror(fp);
  R2I2_CHECK_GOTO(rc, done, fclose(fp) == 0 && !bad, R2I2_IO, "cannot write '%s': %s", path,
                  strerror(errno));
done:
  free(path);
  return rc;
}

int r2i2_results_abandon(r2i2_results **res, const char *reason)
{
  R2I2_CHECK(res && *res, R2I2_INTERNAL, "r2i2_results_abandon: no open results");
  r2i2_results *r = *res;
  *res = NULL;
  int rc = 0;
  R2I2_CALL_GOTO(rc, done, write_incomplete(r->partial, reason));
  R2I2_CALL_GOTO(rc, done, remove_tree(r->failed));
  R2I2_CALL_GOTO(rc, done, rename_dir(r->partial, r->failed));
done:
  results_free(r);
  return rc;
}
