/* r2i2 electrothermal — the one file that talks to SUNDIALS IDA: BDF on the implicit
 * system C T' = f(T) of the `sheet` model, whose consistent capacity matrix C an ODE
 * integrator (CVODE: y' = f) cannot take, with KLU on the analytic sparse Jacobian
 * dF/dy + c_j dF/dy' (CSR). IDA's return flags and its error handler's messages are
 * translated to r2i2 errors here. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "core/error.h"
#include "physics/electrothermal/et_private.h"

struct et_ida {
  SUNContext ctx;
  void *mem;
  N_Vector y, yp, dky, atol;
  SUNMatrix J;
  SUNLinearSolver LS;
  int n, nroots;
  et_res_fn res;
  et_resjac_fn jac;
  et_root_fn g;
  void *user;
  char last[512];            /* IDA's last error message */
};

static int ida_res(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void *data)
{
  et_ida *s = data;
  return s->res(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), N_VGetArrayPointer(r), s->user);
}

static int ida_jac(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector r, SUNMatrix J, void *data,
                   N_Vector t1, N_Vector t2, N_Vector t3)
{
  et_ida *s = data;
  return s->jac(t, cj, N_VGetArrayPointer(y), SUNSparseMatrix_IndexPointers(J), SUNSparseMatrix_IndexValues(J),
                SUNSparseMatrix_Data(J), s->user);
}

static int ida_root(sunrealtype t, N_Vector y, N_Vector yp, sunrealtype *g, void *data)
{
  et_ida *s = data;
  return s->g(t, N_VGetArrayPointer(y), g, s->user);
}

static void ida_error(int code, const char *module, const char *function, char *msg, void *data)
{
  et_ida *s = data;
  snprintf(s->last, sizeof s->last, "%s in %s: %s", module, function, msg);
}

static int ida_flag(et_ida *s, int flag, const char *what)
{
  if (flag >= 0)
    return 0;
  char *name = IDAGetReturnFlagName(flag);
  int numeric = flag == IDA_TOO_MUCH_WORK || flag == IDA_ERR_FAIL || flag == IDA_CONV_FAIL ||
                flag == IDA_LSETUP_FAIL || flag == IDA_LSOLVE_FAIL || flag == IDA_RES_FAIL ||
                flag == IDA_REP_RES_ERR || flag == IDA_TOO_MUCH_ACC;
  int rc = r2i2_error_set(flag == IDA_MEM_FAIL ? R2I2_MEMORY : numeric ? R2I2_NUMERIC : R2I2_LIBRARY, __FILE__,
                          __LINE__, __func__, "%s: IDA %s (%s)", what, name ? name : "error",
                          s->last[0] ? s->last : "no message");
  free(name);
  return rc;
}

int et_ida_create(int n, int nnz, int ntemps, double rtol, double atol_t, double atol_e, double max_step,
                  et_res_fn res, et_resjac_fn jac, void *user, et_ida **out)
{
  *out = NULL;
  et_ida *s = calloc(1, sizeof *s);
  R2I2_CHECK(s, R2I2_MEMORY, "cannot allocate the time integrator");
  s->n = n;
  s->res = res;
  s->jac = jac;
  s->user = user;
  int rc = 0;
  R2I2_CHECK_GOTO(rc, fail, SUNContext_Create(NULL, &s->ctx) == 0, R2I2_LIBRARY, "cannot create a SUNDIALS context");
  s->y = N_VNew_Serial(n, s->ctx);
  s->yp = N_VNew_Serial(n, s->ctx);
  s->dky = N_VNew_Serial(n, s->ctx);
  s->atol = N_VNew_Serial(n, s->ctx);
  s->J = SUNSparseMatrix(n, n, nnz, CSR_MAT, s->ctx);
  R2I2_CHECK_GOTO(rc, fail, s->y && s->yp && s->dky && s->atol && s->J, R2I2_MEMORY,
                  "cannot allocate SUNDIALS vectors and matrix (n = %d, nnz = %d)", n, nnz);
  double *a = N_VGetArrayPointer(s->atol);
  for (int i = 0; i < n; ++i)
    a[i] = i < ntemps ? atol_t : atol_e;
  N_VConst(0.0, s->y);
  N_VConst(0.0, s->yp);
  s->LS = SUNLinSol_KLU(s->y, s->J, s->ctx);
  s->mem = IDACreate(s->ctx);
  R2I2_CHECK_GOTO(rc, fail, s->LS && s->mem, R2I2_LIBRARY, "cannot create IDA with KLU");
  /* AMD on A + A^T: the Jacobian is structurally symmetric (COLAMD, the default, fills more) */
  R2I2_CHECK_GOTO(rc, fail, SUNLinSol_KLUSetOrdering(s->LS, 0) == 0, R2I2_LIBRARY, "cannot set the KLU ordering");
  R2I2_CALL_GOTO(rc, fail, ida_flag(s, IDASetErrHandlerFn(s->mem, ida_error, s), "setting up IDA"));
  R2I2_CALL_GOTO(rc, fail, ida_flag(s, IDAInit(s->mem, ida_res, 0.0, s->y, s->yp), "setting up IDA"));
  R2I2_CALL_GOTO(rc, fail, ida_flag(s, IDASetUserData(s->mem, s), "setting up IDA"));
  R2I2_CALL_GOTO(rc, fail, ida_flag(s, IDASVtolerances(s->mem, rtol, s->atol), "setting tolerances"));
  R2I2_CALL_GOTO(rc, fail, ida_flag(s, IDASetLinearSolver(s->mem, s->LS, s->J), "attaching the linear solver"));
  R2I2_CALL_GOTO(rc, fail, ida_flag(s, IDASetJacFn(s->mem, ida_jac), "attaching the Jacobian"));
  R2I2_CALL_GOTO(rc, fail, ida_flag(s, IDASetMaxStep(s->mem, max_step), "setting max_step"));
  R2I2_CALL_GOTO(rc, fail, ida_flag(s, IDASetMaxNumSteps(s->mem, 100000), "setting the step budget"));
  R2I2_CALL_GOTO(rc, fail, ida_flag(s, IDASetNoInactiveRootWarn(s->mem), "setting up root finding"));
  *out = s;
  return 0;
fail:
  et_ida_destroy(&s);
  return rc;
}

int et_ida_tolerances(et_ida *s, int ntemps, double rtol, double atol_t, double atol_e, double max_step)
{
  double *a = N_VGetArrayPointer(s->atol);
  for (int i = 0; i < s->n; ++i)
    a[i] = i < ntemps ? atol_t : atol_e;
  R2I2_CALL(ida_flag(s, IDASVtolerances(s->mem, rtol, s->atol), "setting tolerances"));
  return ida_flag(s, IDASetMaxStep(s->mem, max_step), "setting max_step");
}

void et_ida_destroy(et_ida **ps)
{
  if (!ps || !*ps)
    return;
  et_ida *s = *ps;
  IDAFree(&s->mem);
  if (s->LS)
    SUNLinSolFree(s->LS);
  if (s->J)
    SUNMatDestroy(s->J);
  N_Vector v[4] = {s->y, s->yp, s->dky, s->atol};
  for (int k = 0; k < 4; ++k)
    if (v[k])
      N_VDestroy(v[k]);
  if (s->ctx)
    SUNContext_Free(&s->ctx);
  free(s);
  *ps = NULL;
}

int et_ida_restart(et_ida *s, double t0, const double *y0, const double *yp0, double t_stop, et_root_fn g,
                   int nroots)
{
  memcpy(N_VGetArrayPointer(s->y), y0, (size_t)s->n * sizeof *y0);
  memcpy(N_VGetArrayPointer(s->yp), yp0, (size_t)s->n * sizeof *yp0);
  s->last[0] = 0;
  R2I2_CALL(ida_flag(s, IDAReInit(s->mem, t0, s->y, s->yp), "restarting IDA"));
  R2I2_CALL(ida_flag(s, IDASetStopTime(s->mem, t_stop), "setting the stop time"));
  s->g = g;
  if (nroots > 0 || s->nroots > 0)
    R2I2_CALL(ida_flag(s, IDARootInit(s->mem, g ? nroots : 0, g ? ida_root : NULL), "setting up root finding"));
  s->nroots = g ? nroots : 0;
  return 0;
}

int et_ida_stop_time(et_ida *s, double t_stop)
{
  return ida_flag(s, IDASetStopTime(s->mem, t_stop), "setting the stop time");
}

int et_ida_step(et_ida *s, double t_stop, double *t, int *roots)
{
  sunrealtype tr = 0;
  int flag = IDASolve(s->mem, t_stop, &tr, s->y, s->yp, IDA_ONE_STEP);
  R2I2_CALL(ida_flag(s, flag, "integrating the heat equation"));
  *t = flag == IDA_TSTOP_RETURN ? t_stop : tr;
  for (int k = 0; k < ET_NROOTS; ++k)
    roots[k] = 0;
  if (flag == IDA_ROOT_RETURN)
    R2I2_CALL(ida_flag(s, IDAGetRootInfo(s->mem, roots), "reading the roots"));
  return 0;
}

int et_ida_state_at(et_ida *s, double t, double *y)
{
  R2I2_CALL(ida_flag(s, IDAGetDky(s->mem, t, 0, s->dky), "interpolating the state"));
  memcpy(y, N_VGetArrayPointer(s->dky), (size_t)s->n * sizeof *y);
  return 0;
}

const double *et_ida_state(const et_ida *s) { return N_VGetArrayPointer(s->y); }

void et_ida_stats(const et_ida *s, long *steps, long *res_evals, long *jac_evals)
{
  long a = 0, r = 0, j = 0;
  IDAGetNumSteps(s->mem, &a);
  IDAGetNumResEvals(s->mem, &r);
  IDAGetNumJacEvals(s->mem, &j);
  *steps = a;
  *res_evals = r;
  *jac_evals = j;
}
