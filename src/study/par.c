#include "study/par.h"

#include <stdio.h>
#include <stdlib.h>

#ifdef R2I2_HAVE_MPI
#include <mpi.h>
#endif

static int par_rank, par_size = 1, par_started;

static int under_launcher(void)
{
  return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
}

void r2i2_par_init(int *argc, char ***argv)
{
#ifdef R2I2_HAVE_MPI
  if (par_started || !under_launcher())
    return;
  MPI_Init(argc, argv);
  par_started = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &par_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &par_size);
  if (par_rank != 0 && !freopen("/dev/null", "w", stdout))
    fprintf(stderr, "r2i2: rank %d: cannot silence stdout\n", par_rank);
#else
  (void)argc;
  (void)argv;
  if (under_launcher())
    fprintf(stderr, "r2i2: started under an MPI launcher, but this build has no MPI: every rank runs every point\n");
#endif
}

void r2i2_par_finalize(void)
{
#ifdef R2I2_HAVE_MPI
  if (par_started)
    MPI_Finalize();
#endif
  par_started = 0;
}

int r2i2_par_rank(void) { return par_rank; }
int r2i2_par_size(void) { return par_size; }

void r2i2_par_max_ints(int *v, int n)
{
#ifdef R2I2_HAVE_MPI
  if (par_started && par_size > 1)
    MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
#else
  (void)v;
  (void)n;
#endif
}

void r2i2_par_sum_ints(int *v, int n)
{
#ifdef R2I2_HAVE_MPI
  if (par_started && par_size > 1)
    MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
#else
  (void)v;
  (void)n;
#endif
}
