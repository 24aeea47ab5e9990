/* r2i2 — the command line. Exit codes: 0 success, 64 usage, 65 bad case, 66 missing
 * input, 70 internal error, 1 numerical failure with partial results kept. */
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "case/case.h"
#include "core/error.h"
#include "core/log.h"
#include "scene/plan.h"
#include "scene/scene.h"
#include "study/par.h"
#include "study/study.h"
#include "study/sweep.h"
#include "opt/inverse.h"

static const char usage_text[] =
    "usage: r2i2 [options] COMMAND CASE_DIR\n"
    "\n"
    "Simulate rapidly reconfigurable inextensible inflatables: Joule-heated fabric\n"
    "heaters that form and release seals between heat-sealable sheets.\n"
    "\n"
    "commands:\n"
    "  run CASE_DIR     run the case's stages; results in CASE_DIR/results/\n"
    "  check CASE_DIR   validate the case, print the resolved SI values and which\n"
    "                   physics each stage would run, and why\n"
    "  mesh CASE_DIR    mesh only: CASE_DIR/mesh/ gets mesh.png and fields.xdmf (a\n"
    "                   run's CASE_DIR/results/ is left as it is)\n"
    "  sweep CASE_DIR --param KEY=V1,V2,... [--param ...] [--jobs N] [--report KEY]\n"
    "                   run the case at every point of the grid of values, each in\n"
    "                   CASE_DIR/sweep/NNN/; table in CASE_DIR/sweep/sweep.csv\n"
    "  inverse CASE_DIR [--jobs N]\n"
    "                   design the heater geometry for the case's inverse: targets by\n"
    "                   basin-hopping; results in CASE_DIR/inverse/ (docs/inverse.md)\n"
    "  study cooldown CASE_DIR --power P1,P2,... [--jobs N]\n"
    "                   heat-up and cool-down times, steady peak temperature and seal\n"
    "                   width against the drive of the case's heater (W, V or A;\n"
    "                   CASE_DIR/study-cooldown/cooldown.csv, .png)\n"
    "  study seal-width CASE_DIR [--power P1,...] [--time T1,...] [--jobs N]\n"
    "                   seal width formed against heater power and heating time, and\n"
    "                   the bend angle it gives beside the nominal trace width's\n"
    "                   (CASE_DIR/study-seal-width/seal_width.csv, .png)\n"
    "  study accuracy CASE_DIR [--param KEY=L1,L2,L3 ...] [--compare KEY=A,B,...]\n"
    "                 [--report KEY ...]\n"
    "                   refinement ladder: each quantity, its estimated error and the\n"
    "                   wall time (CASE_DIR/study-accuracy/accuracy.csv, .png);\n"
    "                   --compare runs the ladder per value, all against the last\n"
    "                   sweeps and studies: --force reruns points done earlier; under\n"
    "                   mpirun the points are shared among the ranks\n"
    "\n"
    "options:\n"
    "  --set KEY=VALUE  override a case value, e.g. --set mesh.size_min=\"0.25 mm\"\n"
    "                   or --set 'stages[0].heaters.diamond=\"5 W\"' (repeatable)\n"
    "  -q, --quiet      warnings and errors only\n"
    "  -v, --verbose    more detail (and the error trace on failure)\n"
    "  --no-progress    no live progress line even on a terminal\n"
    "  --all-physics    run: every physics in every stage, skipping the planner (to\n"
    "                   measure the time the planner saves; not for results)\n"
    "  --restart        (run) continue from the checkpoint of the last failed or\n"
    "                   interrupted run (CASE/results.failed/checkpoint.r2i2)\n"
    "  -h, --help       this text\n"
    "  --version        versions of r2i2 and of every library it uses\n"
    "\n"
    "examples:\n"
    "  r2i2 check cases/bend-diamond-28x28\n"
    "  r2i2 mesh cases/heat-strip-30x4 --set mesh.size_min=\"0.25 mm\"\n"
    "  r2i2 run cases/bend-diamond-28x28\n"
    "  r2i2 sweep cases/svg-diamond --param mesh.size_min=\"1.5 mm\",\"1 mm\",\"0.75 mm\" \\\n"
    "       --report mesh.triangles --report wall_time\n"
    "  r2i2 study cooldown cases/seal-strip-30x4 --power '1,1.5,2,3 W'\n"
    "\n"
    "  r2i2 help COMMAND (or r2i2 COMMAND --help) for one command\n"
    "\n"
    "exit status: 0 success, 64 usage error, 65 bad case (syntax, unit, value,\n"
    "geometry), 66 missing input file, 70 internal or library error (gmsh failed),\n"
    "71 out of memory, 74 results could not be written (I/O), 75 over a budget in\n"
    "limits: (results.failed/ keeps a checkpoint; --restart continues), 1 numerical\n"
    "failure (partial results kept in CASE_DIR/results.failed/), 130 interrupted\n"
    "by SIGINT or SIGTERM (previous results kept, this run's in results.failed/).\n"
    "See docs/cli.md and docs/case-format.md.\n";

/* r2i2 help COMMAND, r2i2 COMMAND --help */
typedef struct {
  const char *name;
  const char *text;
} command_help;

static const command_help command_helps[] = {
    {"run", "usage: r2i2 run CASE_DIR [--set KEY=VALUE ...] [-q|-v] [--no-progress] [--restart]\n"
            "                          [--all-physics]\n"
            "\n"
            "Read and check the case, mesh it, run every stage with the physics the plan gives\n"
            "it. Results go to CASE_DIR/results.partial/ and replace CASE_DIR/results/ only when\n"
            "the run finishes; a failed or interrupted run keeps its files in results.failed/.\n"
            "--restart continues from the checkpoint in results.failed/ (docs/cli.md#restart).\n"
            "Exit status: 0, 1 numerical failure, 64, 65, 66, 70, 71, 74, 75, 130 (r2i2 --help).\n"},
    {"check", "usage: r2i2 check CASE_DIR [--set KEY=VALUE ...]\n"
              "\n"
              "Read and check the case; print it with every value resolved to SI, the material\n"
              "properties with their sources, and the plan: which physics each stage would run\n"
              "and why. Writes nothing. Exit status: 0, 64, 65, 66.\n"},
    {"mesh", "usage: r2i2 mesh CASE_DIR [--set KEY=VALUE ...]\n"
             "\n"
             "Mesh only: CASE_DIR/mesh/ gets mesh.png, fields.h5/fields.xdmf with the region\n"
             "tags and summary.json with the mesh statistics. A run's CASE_DIR/results/ is\n"
             "left as it is. Exit status: 0, 64, 65, 66, 70 (gmsh failed), 74, 75, 130.\n"},
    {"sweep", "usage: r2i2 sweep CASE_DIR --param KEY=V1,V2,... [--param ...] [--report KEY ...]\n"
              "                             [--jobs N] [--force] [--set KEY=VALUE ...]\n"
              "\n"
              "Run the case at every point of the grid (the last --param varies fastest), each\n"
              "point in CASE_DIR/sweep/points/KEY=VALUE/ (CASE_DIR/sweep/NNN links to them);\n"
              "points done earlier with the same case and values are not run again (--force\n"
              "reruns them). Table: CASE_DIR/sweep/sweep.csv; --report keys are printed and,\n"
              "with one --param, plotted. Exit status 1 when a point failed.\n"},
    {"study", "usage: r2i2 study cooldown CASE_DIR --power P1,P2,... [--jobs N] [--force]\n"
              "       r2i2 study seal-width CASE_DIR [--power P1,...] [--time T1,...] [--jobs N]\n"
              "       r2i2 study accuracy CASE_DIR [--param KEY=L1,L2,L3 ...] [--compare KEY=A,B,...]\n"
              "                           [--report KEY ...]\n"
              "\n"
              "cooldown: heat-up and cool-down times, steady peak temperature and seal width\n"
              "against the heater's drive (--power in W, V or A).\n"
              "seal-width: the seal width formed against power and heating time, and the bend\n"
              "angle it gives. accuracy: a refinement ladder, each quantity's estimated error\n"
              "and the wall time; --compare runs the ladder for each value of one more key and\n"
              "measures them all against the last value's. See docs/cli.md and docs/accuracy.md.\n"},
    {"inverse", "usage: r2i2 inverse CASE_DIR [--jobs N] [--set KEY=VALUE ...]\n"
                "\n"
                "Design the heater geometry for the case's inverse: targets by basin-hopping;\n"
                "results in CASE_DIR/inverse/ (docs/inverse.md).\n"},
};

/* The help of one command (0), or the whole usage for an unknown or missing one. */
static int print_help(const char *command)
{
  for (size_t i = 0; command && i < sizeof command_helps / sizeof command_helps[0]; ++i)
    if (!strcmp(command, command_helps[i].name)) {
      fputs(command_helps[i].text, stdout);
      return 0;
    }
  if (command && strcmp(command, "help")) {
    fprintf(stderr, "r2i2: no command '%s' (expected run, check, mesh, sweep, study or inverse)\n", command);
    return 64;
  }
  fputs(usage_text, stdout);
  return 0;
}

enum { MAX_SETS = 128 };

/* Set by SIGINT/SIGTERM; the run checks it between its phases and steps and stops
 * cleanly (exit 130, previous results kept, this run's in results.failed/; gmsh meshing
 * runs in a child process the run kills, membrane steps check it); a second signal ends the
 * process at once, as the default action would (results.partial/ is then left behind). */
static volatile sig_atomic_t stop_requested;

/* The folders a run or mesh writes (CASE/results.partial and CASE/results.failed, or the
 * mesh's): set before the handlers are installed, read only by the handler. A second
 * signal quits at once, but first renames the partial folder to the failed one with an
 * INCOMPLETE note (rename, open and write are async-signal-safe), so no results.partial/
 * is left beside good results; when a failed folder is already there the rename fails
 * and the next run removes the partial one. */
static char quit_partial[4096], quit_failed[4096], quit_note[4200];

static void on_stop_signal(int sig)
{
  static const char note[] = "\nr2i2: stopping at the end of the current phase "
                             "(signal again to quit at once)\n";
  static const char incomplete[] = "This run did not finish; these files are what it wrote before it stopped.\n"
                                   "reason: interrupted: a second signal quit at once\n";
  if (stop_requested) {
    if (quit_partial[0] && rename(quit_partial, quit_failed) == 0) {
      int fd = open(quit_note, O_WRONLY | O_CREAT | O_TRUNC, 0666);
      if (fd >= 0) {
        ssize_t ignored = write(fd, incomplete, sizeof incomplete - 1);
        (void)ignored;
        close(fd);
      }
    }
    signal(sig, SIG_DFL);
    raise(sig);
    return;
  }
  stop_requested = 1;
  ssize_t ignored = write(STDERR_FILENO, note, sizeof note - 1);
  (void)ignored;
}

static void install_stop_handlers(void)
{
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART; /* a signal must not turn a file write into a failure */
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
}

typedef struct {
  const char *command;
  const char *study;
  const char *power;
  const char *time;
  int force;
  const char *case_dir;
  const char *sets[MAX_SETS];
  int nsets;
  r2i2_log_level verbosity;
  int progress;
  const char *params[R2I2_SWEEP_MAX_PARAMS];
  int nparams;
  const char *report[R2I2_SWEEP_MAX_REPORT];
  int nreport;
  const char *compare;
  int jobs;
  int all_physics;
  int restart;
} cli_args;

__attribute__((format(printf, 1, 2))) static int usage_error(const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "r2i2: ");
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\nTry 'r2i2 --help'.\n");
  va_end(ap);
  return 64;
}

/* Returns -1 to go on, or an exit status. */
static int parse_args(int argc, char **argv, cli_args *a)
{
  memset(a, 0, sizeof *a);
  a->verbosity = R2I2_LOG_INFO;
  a->progress = 1;
  for (int i = 1; i < argc; ++i) {
    const char *s = argv[i];
    if (!strcmp(s, "-h") || !strcmp(s, "--help")) {
      return print_help(a->command);
    } else if (!strcmp(s, "--version")) {
      r2i2_versions_write(stdout);
      return 0;
    } else if (!strcmp(s, "-q") || !strcmp(s, "--quiet")) {
      a->verbosity = R2I2_LOG_WARN;
    } else if (!strcmp(s, "-v") || !strcmp(s, "--verbose")) {
      a->verbosity = R2I2_LOG_DEBUG;
    } else if (!strcmp(s, "--restart")) {
      a->restart = 1;
    } else if (!strcmp(s, "--no-progress")) {
      a->progress = 0;
    } else if (!strcmp(s, "--all-physics")) {
      a->all_physics = 1;
    } else if (!strcmp(s, "--set") || !strncmp(s, "--set=", 6)) {
      const char *v = s[5] == '=' ? s + 6 : (i + 1 < argc ? argv[++i] : NULL);
      if (!v)
        return usage_error("%s needs KEY=VALUE", "--set");
      if (!strchr(v, '='))
        return usage_error("--set '%s': expected KEY=VALUE", v);
      if (a->nsets == MAX_SETS)
        return usage_error("too many --set options (at most %d)", MAX_SETS);
      a->sets[a->nsets++] = v;
    } else if (!strcmp(s, "--power") || !strcmp(s, "--time")) {
      if (i + 1 >= argc)
        return usage_error("%s needs a value", s);
      *(s[2] == 'p' ? &a->power : &a->time) = argv[++i];
    } else if (!strcmp(s, "--compare")) {
      if (i + 1 >= argc)
        return usage_error("%s needs KEY=A,B[,...]", s);
      if (a->compare)
        return usage_error("--compare '%s': one --compare only (already '%s'); compare the values of one key",
                           argv[i + 1], a->compare);
      a->compare = argv[++i];
    } else if (!strcmp(s, "--force")) {
      a->force = 1;
    } else if (!strcmp(s, "--param") || !strcmp(s, "--report") || !strcmp(s, "--jobs")) {
      if (i + 1 >= argc)
        return usage_error("%s needs a value", s);
      const char *v = argv[++i];
      if (!strcmp(s, "--param")) {
        if (a->nparams == R2I2_SWEEP_MAX_PARAMS)
          return usage_error("too many --param options (at most %d)", R2I2_SWEEP_MAX_PARAMS);
        a->params[a->nparams++] = v;
      } else if (!strcmp(s, "--report")) {
        if (a->nreport == R2I2_SWEEP_MAX_REPORT)
          return usage_error("too many --report options (at most %d)", R2I2_SWEEP_MAX_REPORT);
        a->report[a->nreport++] = v;
      } else {
        char *end = NULL;
        long j = strtol(v, &end, 10);
        if (!*v || *end || j < 1 || j > 256)
          return usage_error("--jobs '%s': expected a whole number from 1 to 256", v);
        a->jobs = (int)j;
      }
    } else if (s[0] == '-' && s[1]) {
      return usage_error("unknown option '%s'", s);
    } else if (!a->command) {
      a->command = s;
    } else if (!strcmp(a->command, "study") && !a->study) {
      a->study = s;
    } else if (!a->case_dir) {
      a->case_dir = s;
    } else {
      return usage_error("unexpected argument '%s'", s);
    }
  }
  if (!a->command)
    return usage_error("%s", "no command given (run, check or mesh)");
  if (!strcmp(a->command, "help"))
    return print_help(a->study ? a->study : a->case_dir);
  if (strcmp(a->command, "run") && strcmp(a->command, "check") && strcmp(a->command, "mesh") &&
      strcmp(a->command, "sweep") && strcmp(a->command, "study") && strcmp(a->command, "inverse"))
    return usage_error("unknown command '%s' (expected run, check, mesh, sweep, study or inverse)", a->command);
  if (!strcmp(a->command, "study")) {
    int status = r2i2_study_check_args(a->study, a->power, a->time, a->nparams, a->nreport, a->compare);
    if (status)
      return usage_error("%s", r2i2_error_message());
  } else if (a->power || a->time) {
    return usage_error("%s", "--power and --time belong to 'study'");
  }
  if (strcmp(a->command, "study") && a->compare)
    return usage_error("--compare '%s' belongs to 'study accuracy'", a->compare);
  if (!strcmp(a->command, "sweep") && a->nparams == 0)
    return usage_error("%s", "sweep needs at least one --param KEY=V1,V2,...");
  if (strcmp(a->command, "sweep") && strcmp(a->command, "study") && (a->nparams || a->nreport || a->force))
    return usage_error("--param, --report and --force belong to '%s' and 'study'", "sweep");
  if (strcmp(a->command, "sweep") && strcmp(a->command, "study") && strcmp(a->command, "inverse") && a->jobs)
    return usage_error("--jobs belongs to '%s', 'study' and 'inverse'", "sweep");
  if (a->all_physics && strcmp(a->command, "run"))
    return usage_error("%s", "--all-physics belongs to 'run'");
  if (a->restart && strcmp(a->command, "run"))
    return usage_error("--restart belongs to '%s'", "run");
  if (!a->case_dir)
    return usage_error("'%s' needs a case directory", a->command);
  return -1;
}

static int fail(int rc, const cli_args *a)
{
  r2i2_error_print(stderr, a->verbosity >= R2I2_LOG_DEBUG);
  return r2i2_code_exit_status(rc);
}

static int cmd_check(const r2i2_case *c)
{
  printf("case '%s' (%s) is valid\n", c->name, c->file);
  printf("----- resolved (SI units) -----\n");
  int rc = r2i2_case_write_resolved(c, stdout);
  if (rc < 0)
    return rc;
  r2i2_plan plan;
  rc = r2i2_plan_make(c, &plan);
  if (rc < 0)
    return rc;
  printf("-----\n");
  r2i2_plan_print(c, &plan, stdout);
  r2i2_plan_free(&plan);
  return 0;
}

int main(int argc, char **argv)
{
  cli_args a;
  int status = parse_args(argc, argv, &a);
  if (status >= 0)
    return status;
  int par = !strcmp(a.command, "sweep") || !strcmp(a.command, "study");
  if (par)
    r2i2_par_init(&argc, &argv);
  r2i2_log *log = NULL;
  if (r2i2_log_create(a.verbosity, &log) < 0)
    return fail(R2I2_MEMORY, &a);
  r2i2_log_set_command(log, argc, argv);
  r2i2_case *c = NULL;
  int rc = r2i2_case_load(a.case_dir, a.nsets, a.sets, log, &c);
  if (rc == 0 && !strcmp(a.command, "check")) {
    rc = cmd_check(c);
  } else if (rc == 0 && !strcmp(a.command, "study")) {
    install_stop_handlers();
    r2i2_sweep_opts so = {.jobs = a.jobs, .nsets = a.nsets, .sets = a.sets, .stop = &stop_requested, .force = a.force};
    r2i2_study_args sa = {a.study, a.power, a.time, a.nparams, a.params, a.nreport, a.report, a.compare};
    rc = r2i2_study_run(a.case_dir, &sa, &so, log);
  } else if (rc == 0 && !strcmp(a.command, "inverse")) {
    install_stop_handlers();
    r2i2_inverse_opts io = {a.nsets, a.sets, a.jobs, &stop_requested};
    rc = r2i2_inverse_run(a.case_dir, &io, log);
  } else if (rc == 0 && !strcmp(a.command, "sweep")) {
    install_stop_handlers();
    r2i2_sweep_opts so = {.jobs = a.jobs, .nsets = a.nsets, .sets = a.sets, .nreport = a.nreport,
                          .stop = &stop_requested, .force = a.force, .strict_report = 1};
    for (int i = 0; i < a.nreport; ++i)
      so.report[i] = a.report[i];
    r2i2_sweep_report sr;
    rc = r2i2_sweep_run(a.case_dir, a.nparams, a.params, &so, log, &sr);
    if (rc == 0 && sr.root)
      printf("%d point(s): %d run, %d done earlier, %d failed; table in %s\n", sr.npoints, sr.nrun, sr.nreused,
             sr.nfailed, sr.table);
    if (rc == 0 && sr.nfailed)
      rc = r2i2_error_set(R2I2_NUMERIC, __FILE__, __LINE__, __func__, "%d of %d sweep point(s) failed (see their run.log)",
                          sr.nfailed, sr.npoints);
  } else if (rc == 0) {
    const char *folder = !strcmp(a.command, "mesh") ? "mesh" : "results";
    snprintf(quit_partial, sizeof quit_partial, "%s/%s.partial", a.case_dir, folder);
    snprintf(quit_failed, sizeof quit_failed, "%s/%s.failed", a.case_dir, folder);
    snprintf(quit_note, sizeof quit_note, "%s/INCOMPLETE", quit_failed);
    install_stop_handlers();
    r2i2_run_opts o = {.progress = a.progress, .mesh_only = !strcmp(a.command, "mesh"), .stop = &stop_requested,
                       .all_physics = a.all_physics, .restart = a.restart};
    r2i2_run_report rep;
    rc = r2i2_scene_run(c, log, &o, &rep);
    if (rc == 0 && a.verbosity >= R2I2_LOG_INFO) {
      printf("%s: %d nodes, %d triangles (min angle %.1f deg)\n", c->name, rep.nodes, rep.triangles, rep.min_angle);
      if (o.mesh_only)
        printf("mesh preview: %s/mesh.png, fields: %s/fields.xdmf\n", rep.results_dir, rep.results_dir);
      else
        printf("%d of %d stage(s) simulated; results in %s/ (open fields.xdmf in ParaView)\n", rep.stages_simulated,
               rep.stages_total, rep.results_dir);
    }
  }
  status = rc < 0 ? fail(rc, &a) : 0;
  r2i2_case_destroy(&c);
  r2i2_log_destroy(&log);
  if (par)
    r2i2_par_finalize();
  return status;
}
