/* r2i2 — sweeps across MPI ranks. Built with MPI (R2I2_HAVE_MPI) and started under
 * mpirun (OMPI_COMM_WORLD_SIZE or PMI_SIZE in the environment), r2i2_par_init starts
 * MPI; otherwise, and in builds without MPI, everything is one rank. Rank 0 alone
 * prints: the other ranks' stdout goes to /dev/null. */
#ifndef R2I2_STUDY_PAR_H
#define R2I2_STUDY_PAR_H

void r2i2_par_init(int *argc, char ***argv);
void r2i2_par_finalize(void);
int r2i2_par_rank(void);
int r2i2_par_size(void);
/* Every rank's status[k] combined (largest value): each rank fills its own points, 0 elsewhere. */
void r2i2_par_max_ints(int *v, int n);
void r2i2_par_sum_ints(int *v, int n);

#endif
