/* The smallest program against an installed libviv_mpi, built with
 *     mpicc mpi_consumer.c $(pkg-config --cflags --libs viv-mpi)
 * and run with mpirun -n N: a sweep over U_r = 4.8, 5.6, 6.4 shared out over
 * the ranks (short runs: 20 s, the last 10 s measured).  Rank 0 prints the
 * row of U_r = 6.4 in full precision: the row `viv sweep --ur 6.4 --t-end 20
 * --window 10` prints after its U_r, whatever the number of ranks. */
#include <stdio.h>
#include <viv/mpi.h>

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    double ur[] = {4.8, 5.6, 6.4}, out[3 * VIV_NMEASURES];
    viv_model *m = NULL;
    viv_response *r = NULL;
    int rc = viv_model_new(&m);
    if (!rc)
        rc = viv_response_new(&r);
    if (!rc)
        rc = viv_response_set_times(r, 20, 10);
    /* Collective: every rank makes the call, and every rank gets every row. */
    if (!rc)
        rc = viv_mpi_response_sweep(r, m, ur, 3, out, MPI_COMM_WORLD);
    if (rank == 0 && !rc)
        printf("%.17g,%.17g,%.17g,%.17g\n", out[8], out[9], out[10], out[11]);
    else if (rank == 0)
        fprintf(stderr, "mpi_consumer: %s\n", viv_last_errmsg());
    viv_response_free(r);
    viv_model_free(m);
    MPI_Finalize();
    return rc ? 1 : 0;
}
