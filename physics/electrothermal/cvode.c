/* r2i2 electrothermal — the one file that talks to SUNDIALS: CVODE BDF with the KLU
 * sparse direct solver on the analytic Jacobian (CSR). CVODE's return flags and its
 * error handler's messages are translated to r2i2 errors here. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "core/error.h"
#include "physics/electrothermal/et_private.h"

struct et_cvode {
  SUNContext ctx;
  void *mem;
  N_Vector y, dky, atol;
  SUNMatrix J;
  SUNLinearSolver LS;
  int n, initialised, nroots;
  et_rhs_fn f;
  et_jac_fn jac;
  et_psetup_fn psetup;
  et_psolve_fn psolve;
  et_root_fn g;
  void *user;
  char last[512];            /* CVODE's last error message */
};

static int cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *data)
{
  et_cvode *cv = data;
  return cv->f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), cv->user);
}

static int cv_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *data, N_Vector t1, N_Vector t2,
                  N_Vector t3)
{
  et_cvode *cv = data;
  return cv->jac(t, N_VGetArrayPointer(y), SUNSparseMatrix_IndexPointers(J), SUNSparseMatrix_IndexValues(J),
                 SUNSparseMatrix_Data(J), cv->user);
}

static int cv_psetup(sunrealtype t, N_Vector y, N_Vector fy, sunbooleantype jok, sunbooleantype *jcur,
                     sunrealtype gamma, void *data)
{
  et_cvode *cv = data;
  *jcur = SUNTRUE;
  return cv->psetup(t, N_VGetArrayPointer(y), gamma, cv->user);
}

static int cv_psolve(sunrealtype t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z, sunrealtype gamma,
                     sunrealtype delta, int lr, void *data)
{
  et_cvode *cv = data;
  return cv->psolve(N_VGetArrayPointer(r), N_VGetArrayPointer(z), cv->user);
}

static int cv_root(sunrealtype t, N_Vector y, sunrealtype *g, void *data)
{
  et_cvode *cv = data;
  return cv->g(t, N_VGetArrayPointer(y), g, cv->user);
}

static void cv_error(int code, const char *module, const char *function, char *msg, void *data)
{
  et_cvode *cv = data;
  snprintf(cv->last, sizeof cv->last, "%s in %s: %s", module, function, msg);
}

static int cv_flag(et_cvode *cv, int flag, const char *what)
{
  if (flag >= 0)
    return 0;
  char *name = CVodeGetReturnFlagName(flag);
  int rc = r2i2_error_set(flag == CV_MEM_FAIL ? R2I2_MEMORY
                          : (flag == CV_TOO_MUCH_WORK || flag == CV_ERR_FAILURE || flag == CV_CONV_FAILURE ||
                             flag == CV_LSETUP_FAIL || flag == CV_LSOLVE_FAIL || flag == CV_RHSFUNC_FAIL ||
                             flag == CV_REPTD_RHSFUNC_ERR || flag == CV_UNREC_RHSFUNC_ERR ||
                             flag == CV_TOO_CLOSE)
                              ? R2I2_NUMERIC
                              : R2I2_LIBRARY,
                          __FILE__, __LINE__, __func__, "%s: CVODE %s (%s)", what, name ? name : "error",
                          cv->last[0] ? cv->last : "no message");
  free(name);
  return rc;
}

int et_cvode_tolerances(et_cvode *cv, int ntemps, double rtol, double atol_t, double atol_e, double max_step)
{
  double *a = N_VGetArrayPointer(cv->atol);
  for (int i = 0; i < cv->n; ++i)
    a[i] = i < ntemps ? atol_t : atol_e;
  R2I2_CALL(cv_flag(cv, CVodeSVtolerances(cv->mem, rtol, cv->atol), "setting tolerances"));
  return cv_flag(cv, CVodeSetMaxStep(cv->mem, max_step), "setting max_step");
}

int et_cvode_create(int n, int nnz, int ntemps, double rtol, double atol_t, double atol_e, double max_step,
                    et_rhs_fn f, et_jac_fn jac, et_psetup_fn psetup, et_psolve_fn psolve, void *user,
                    et_cvode **out)
{
  *out = NULL;
  et_cvode *cv = calloc(1, sizeof *cv);
  R2I2_CHECK(cv, R2I2_MEMORY, "cannot allocate the time integrator");
  cv->n = n;
  cv->f = f;
  cv->jac = jac;
  cv->psetup = psetup;
  cv->psolve = psolve;
  cv->user = user;
  int rc = 0;
  R2I2_CHECK_GOTO(rc, fail, SUNContext_Create(NULL, &cv->ctx) == 0, R2I2_LIBRARY, "cannot create a SUNDIALS context");
  cv->y = N_VNew_Serial(n, cv->ctx);
  cv->dky = N_VNew_Serial(n, cv->ctx);
  cv->atol = N_VNew_Serial(n, cv->ctx);
  if (jac)
    cv->J = SUNSparseMatrix(n, n, nnz, CSR_MAT, cv->ctx);
  R2I2_CHECK_GOTO(rc, fail, cv->y && cv->dky && cv->atol && (cv->J || !jac), R2I2_MEMORY,
                  "cannot allocate SUNDIALS vectors and matrix (n = %d, nnz = %d)", n, nnz);
  double *a = N_VGetArrayPointer(cv->atol);
  for (int i = 0; i < n; ++i)
    a[i] = i < ntemps ? atol_t : atol_e;
  N_VConst(0.0, cv->y);
  cv->LS = jac ? SUNLinSol_KLU(cv->y, cv->J, cv->ctx) : SUNLinSol_SPGMR(cv->y, SUN_PREC_LEFT, 30, cv->ctx);
  cv->mem = CVodeCreate(CV_BDF, cv->ctx);
  R2I2_CHECK_GOTO(rc, fail, cv->LS && cv->mem, R2I2_LIBRARY, "cannot create CVODE with %s", jac ? "KLU" : "GMRES");
  /* AMD on A + A^T: the Jacobian is structurally symmetric (COLAMD, the default, fills more) */
  if (jac)
    R2I2_CHECK_GOTO(rc, fail, SUNLinSol_KLUSetOrdering(cv->LS, 0) == 0, R2I2_LIBRARY, "cannot set the KLU ordering");
  R2I2_CALL_GOTO(rc, fail, cv_flag(cv, CVodeSetErrHandlerFn(cv->mem, cv_error, cv), "setting up CVODE"));
  R2I2_CALL_GOTO(rc, fail, cv_flag(cv, CVodeInit(cv->mem, cv_rhs, 0.0, cv->y), "setting up CVODE"));
  R2I2_CALL_GOTO(rc, fail, cv_flag(cv, CVodeSetUserData(cv->mem, cv), "setting up CVODE"));
  R2I2_CALL_GOTO(rc, fail, cv_flag(cv, CVodeSVtolerances(cv->mem, rtol, cv->atol), "setting tolerances"));
  R2I2_CALL_GOTO(rc, fail, cv_flag(cv, CVodeSetLinearSolver(cv->mem, cv->LS, cv->J), "attaching the linear solver"));
  if (jac)
    R2I2_CALL_GOTO(rc, fail, cv_flag(cv, CVodeSetJacFn(cv->mem, cv_jac), "attaching the Jacobian"));
  else
    R2I2_CALL_GOTO(rc, fail, cv_flag(cv, CVodeSetPreconditioner(cv->mem, cv_psetup, cv_psolve), "attaching the preconditioner"));
  R2I2_CALL_GOTO(rc, fail, cv_flag(cv, CVodeSetMaxStep(cv->mem, max_step), "setting max_step"));
  R2I2_CALL_GOTO(rc, fail, cv_flag(cv, CVodeSetMaxNumSteps(cv->mem, 100000), "setting the step budget"));
  R2I2_CALL_GOTO(rc, fail, cv_flag(cv, CVodeSetNoInactiveRootWarn(cv->mem), "setting up root finding"));
  *out = cv;
  return 0;
fail:
  et_cvode_destroy(&cv);
  return rc;
}

void et_cvode_destroy(et_cvode **pcv)
{
  if (!pcv || !*pcv)
    return;
  et_cvode *cv = *pcv;
  CVodeFree(&cv->mem);
  if (cv->LS)
    SUNLinSolFree(cv->LS);
  if (cv->J)
    SUNMatDestroy(cv->J);
  if (cv->y)
    N_VDestroy(cv->y);
  if (cv->dky)
    N_VDestroy(cv->dky);
  if (cv->atol)
    N_VDestroy(cv->atol);
  if (cv->ctx)
    SUNContext_Free(&cv->ctx);
  free(cv);
  *pcv = NULL;
}

int et_cvode_restart(et_cvode *cv, double t0, const double *y0, double t_stop, et_root_fn g, int nroots)
{
  memcpy(N_VGetArrayPointer(cv->y), y0, (size_t)cv->n * sizeof *y0);
  cv->last[0] = 0;
  R2I2_CALL(cv_flag(cv, CVodeReInit(cv->mem, t0, cv->y), "restarting CVODE"));
  R2I2_CALL(cv_flag(cv, CVodeSetStopTime(cv->mem, t_stop), "setting the stop time"));
  cv->g = g;
  if (nroots > 0 || cv->nroots > 0)
    R2I2_CALL(cv_flag(cv, CVodeRootInit(cv->mem, g ? nroots : 0, g ? cv_root : NULL), "setting up root finding"));
  cv->nroots = g ? nroots : 0;
  return 0;
}

int et_cvode_stop_time(et_cvode *cv, double t_stop)
{
  return cv_flag(cv, CVodeSetStopTime(cv->mem, t_stop), "setting the stop time");
}

int et_cvode_step(et_cvode *cv, double t_stop, double *t, int *roots)
{
  sunrealtype tr = 0;
  int flag = CVode(cv->mem, t_stop, cv->y, &tr, CV_ONE_STEP);
  R2I2_CALL(cv_flag(cv, flag, "integrating the heat equation"));
  *t = flag == CV_TSTOP_RETURN ? t_stop : tr;
  for (int k = 0; k < ET_NROOTS; ++k)
    roots[k] = 0;
  if (flag == CV_ROOT_RETURN)
    R2I2_CALL(cv_flag(cv, CVodeGetRootInfo(cv->mem, roots), "reading the roots"));
  return 0;
}

int et_cvode_state_at(et_cvode *cv, double t, double *y)
{
  R2I2_CALL(cv_flag(cv, CVodeGetDky(cv->mem, t, 0, cv->dky), "interpolating the state"));
  memcpy(y, N_VGetArrayPointer(cv->dky), (size_t)cv->n * sizeof *y);
  return 0;
}

const double *et_cvode_state(const et_cvode *cv) { return N_VGetArrayPointer(cv->y); }

void et_cvode_stats(const et_cvode *cv, long *steps, long *rhs_evals, long *jac_evals)
{
  long s = 0, r = 0, j = 0;
  CVodeGetNumSteps(cv->mem, &s);
  CVodeGetNumRhsEvals(cv->mem, &r);
  CVodeGetNumJacEvals(cv->mem, &j);
  *steps = s;
  *rhs_evals = r;
  *jac_evals = j;
}
