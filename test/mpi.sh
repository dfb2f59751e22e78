#!/bin/sh
# libviv_mpi's tests (make check-mpi): test/mpi/test_mpi.c under mpirun at 1, 2 and 3 ranks
# (3 oversubscribes this 2-core machine: Open MPI then yields while it waits), each in a
# temporary directory of its own (test/run.sh) and bounded by a timeout, so that a deadlock
# fails the test instead of hanging it.  VIV_TEST_TIER=slow (make check-mpi-slow) adds a
# calibration of the VIV model.  Usage: mpi.sh PROGRAM
set -u
PROG=${1:?usage: mpi.sh PROGRAM}
# Open MPI refuses root unless told (CI runs as root).
[ "$(id -u)" = 0 ] && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
status=0
for n in 1 2 3; do
    # One thread per rank: the ranks are the parallelism here.
    OMP_NUM_THREADS=1 timeout 300 sh test/run.sh mpirun -n $n --oversubscribe \
        --mca btl self,vader "$PROG" || { echo "mpi: FAIL at $n ranks"; status=1; }
done
[ $status = 0 ] && echo "mpi: ok"
exit $status
