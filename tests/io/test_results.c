/* The results folder survives a failed run: a first run commits, a second run that
 * abandons leaves results/ byte-identical and keeps its own files in results.failed/
 * with INCOMPLETE, a third run commits and replaces both the results and nothing else;
 * a stale results.partial/ from a killed run is cleaned; an interrupted commit is
 * recovered. */
#define _XOPEN_SOURCE 700 /* nftw */

#include <errno.h>
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "io/results.h"

static const char *case_dir = "results_case";

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
  (void)st;
  (void)ftw;
  return flag == FTW_DP ? rmdir(path) : unlink(path);
}

static void remove_tree(const char *path)
{
  struct stat st;
  if (lstat(path, &st) == 0)
    nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static int exists(const char *path)
{
  struct stat st;
  return lstat(path, &st) == 0;
}

/* Whole file into buf (NUL-terminated); length, or -1 when it cannot be read. */
static long read_file(const char *path, char *buf, size_t n)
{
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return -1;
  size_t len = fread(buf, 1, n - 1, fp);
  buf[len] = '\0';
  fclose(fp);
  return (long)len;
}

static void write_text(const r2i2_results *res, const char *name, const char *text)
{
  char path[512];
  r2i2_results_path(res, name, path, sizeof path);
  FILE *fp = fopen(path, "w");
  CHECK(fp != NULL);
  if (fp) {
    fputs(text, fp);
    fclose(fp);
  }
}

static void check_file(const char *dir, const char *name, const char *want)
{
  char path[512], buf[4096];
  snprintf(path, sizeof path, "%s/%s/%s", case_dir, dir, name);
  long n = read_file(path, buf, sizeof buf);
  CHECK(n == (long)strlen(want));
  CHECK(n >= 0 && memcmp(buf, want, strlen(want)) == 0);
}

int main(void)
{
  remove_tree(case_dir);
  CHECK(mkdir(case_dir, 0777) == 0);

  /* Run 1 commits. */
  r2i2_results *res = NULL;
  CHECK_OK(r2i2_results_open(case_dir, &res));
  CHECK(exists("results_case/results.partial"));
  CHECK(strcmp(r2i2_results_final_dir(res), "results_case/results") == 0);
  char path[512];
  CHECK(strcmp(r2i2_results_path(res, "summary.json", path, sizeof path),
               "results_case/results.partial/summary.json") == 0);
  /* A buffer too short gives an empty path rather than the wrong file. */
  char tiny[8];
  CHECK(strcmp(r2i2_results_path(res, "summary.json", tiny, sizeof tiny), "") == 0);
  write_text(res, "summary.json", "{\"run\": 1}\n");
  write_text(res, "T.csv", "time [s],T_max [K]\n0,300\n");
  CHECK_OK(r2i2_results_commit(&res));
  CHECK(res == NULL);
  CHECK(!exists("results_case/results.partial"));
  CHECK(!exists("results_case/results.previous"));
  check_file("results", "summary.json", "{\"run\": 1}\n");
  check_file("results", "T.csv", "time [s],T_max [K]\n0,300\n");

  /* Run 2 writes different content, then fails: results/ is untouched. */
  CHECK_OK(r2i2_results_open(case_dir, &res));
  write_text(res, "summary.json", "{\"run\": 2}\n");
  CHECK_OK(r2i2_results_abandon(&res, "solver diverged at t = 2.385 s"));
  CHECK(res == NULL);
  check_file("results", "summary.json", "{\"run\": 1}\n");
  check_file("results", "T.csv", "time [s],T_max [K]\n0,300\n");
  check_file("results.failed", "summary.json", "{\"run\": 2}\n");
  char buf[4096];
  CHECK(read_file("results_case/results.failed/INCOMPLETE", buf, sizeof buf) > 0);
  CHECK(strstr(buf, "reason: solver diverged at t = 2.385 s\n") != NULL);
  CHECK(!exists("results_case/results.partial"));

  /* A run killed while writing leaves results.partial/ with junk in a subfolder. */
  CHECK(mkdir("results_case/results.partial", 0777) == 0);
  CHECK(mkdir("results_case/results.partial/sub", 0777) == 0);
  FILE *fp = fopen("results_case/results.partial/sub/junk.txt", "w");
  CHECK(fp != NULL);
  if (fp)
    fclose(fp);

  /* Run 3 starts clean, fails again: results.failed/ is replaced, not merged. */
  CHECK_OK(r2i2_results_open(case_dir, &res));
  CHECK(!exists("results_case/results.partial/sub"));
  write_text(res, "other.txt", "run 3\n");
  CHECK_OK(r2i2_results_abandon(&res, NULL));
  CHECK(!exists("results_case/results.failed/summary.json"));
  check_file("results.failed", "other.txt", "run 3\n");
  CHECK(read_file("results_case/results.failed/INCOMPLETE", buf, sizeof buf) > 0);
  CHECK(strstr(buf, "reason: not given\n") != NULL);
  check_file("results", "summary.json", "{\"run\": 1}\n");

  /* Run 4 commits and replaces: the old T.csv is gone with the old results. */
  CHECK_OK(r2i2_results_open(case_dir, &res));
  write_text(res, "summary.json", "{\"run\": 4}\n");
  CHECK_OK(r2i2_results_commit(&res));
  check_file("results", "summary.json", "{\"run\": 4}\n");
  CHECK(!exists("results_case/results/T.csv"));
  CHECK(!exists("results_case/results.previous"));
  CHECK(!exists("results_case/results.failed")); /* run 3's failure is stale beside a success */

  /* A commit killed between its renames: results.previous/ and no results/. open()
   * puts the previous success back before anything else. */
  CHECK(rename("results_case/results", "results_case/results.previous") == 0);
  CHECK_OK(r2i2_results_open(case_dir, &res));
  check_file("results", "summary.json", "{\"run\": 4}\n");
  CHECK(!exists("results_case/results.previous"));
  CHECK_OK(r2i2_results_abandon(&res, "test"));

  /* A file where a results folder goes is refused, not deleted. */
  CHECK(mkdir("results_file", 0777) == 0 || errno == EEXIST);
  fp = fopen("results_file/results", "w");
  CHECK(fp != NULL);
  if (fp) {
    fputs("my notes\n", fp);
    fclose(fp);
  }
  CHECK_FAILS(r2i2_results_open("results_file", &res), R2I2_IO, "results_file/results' is not a folder");
  CHECK(res == NULL);
  CHECK(read_file("results_file/results", buf, sizeof buf) > 0 && strcmp(buf, "my notes\n") == 0);
  CHECK(!exists("results_file/results.partial"));
  unlink("results_file/results");
  rmdir("results_file");

  /* Errors name the folder. */
  CHECK_FAILS(r2i2_results_open("no_such_case_dir", &res), R2I2_MISSING, "no_such_case_dir");
  CHECK(res == NULL);
  CHECK_FAILS(r2i2_results_open("results_case/results/summary.json", &res), R2I2_MISSING,
              "is not a folder");
  CHECK_FAILS(r2i2_results_commit(&res), R2I2_INTERNAL, "no open results");

  /* A case folder that cannot be written (skipped as root, who may write anyway). */
  if (geteuid() != 0) {
    CHECK(mkdir("results_ro", 0555) == 0 || errno == EEXIST);
    CHECK_FAILS(r2i2_results_open("results_ro", &res), R2I2_IO, "results_ro/results.partial");
    rmdir("results_ro");
  }

  remove_tree(case_dir);
  return check_result("test_io_results");
}
