/* Writes the checkpoint harness's seed checkpoints (test/fuzz/corpus/ckpt
 * and ckpt_sum; ckpt_sum without the checksum, which that harness appends):
 * runs of ckpt_config.h stopped after 10, 20 and 30 iterations.
 * Usage: mkseeds DIR_CKPT DIR_CKPT_SUM */
#include <stdio.h>
#include <string.h>

#include "ckpt_config.h"

static int stop_at(long done, long total, void *user)
{
    (void)total;
    return done >= *(long *)user;
}

static int copy(const char *from, const char *to, long drop)
{
    FILE *f = fopen(from, "rb"), *g = fopen(to, "wb");
    if (!f || !g)
        return 1;
    static unsigned char buf[1 << 20];
    size_t n = fread(buf, 1, sizeof buf, f);
    fwrite(buf, 1, n - (size_t)drop, g);
    fclose(f);
    return fclose(g) != 0;
}

int main(int argc, char **argv)
{
    if (argc != 3)
        return 2;
    for (long stop = 10; stop <= 30; stop += 10) {
        char tmp[] = "mkseeds.ckpt", a[4096], b[4096];
        long s = stop;
        viv_mcmc *m = ckpt_config(tmp);
        viv_mcmc_set_progress(m, stop_at, &s);
        if (viv_mcmc_run(m) != VIV_MCMC_STOPPED)
            return 1;
        viv_mcmc_free(m);
        snprintf(a, sizeof a, "%s/stopped-at-%ld", argv[1], stop);
        snprintf(b, sizeof b, "%s/stopped-at-%ld", argv[2], stop);
        if (copy(tmp, a, 0) || copy(tmp, b, 8))
            return 1;
        remove(tmp);
    }
    return 0;
}
