/* Writes the seeds of the checkpoint and chain harnesses (test/fuzz/corpus/
 * ckpt, ckpt_sum, chain, chain_sum; the _sum ones without the checksum,
 * which those harnesses append): runs of ckpt_config.h stopped after 10, 20
 * and 30 iterations, and blobs of their chain 1 (viv_mcmc_export_chain)
 * with every sample, with the last 5 and with the state alone.
 * Usage: mkseeds DIR_CKPT DIR_CKPT_SUM [DIR_CHAIN DIR_CHAIN_SUM] */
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

/* Chain 1 of m (stopped after `stop`) from 0, stop - 5 and stop. */
static int chain_seeds(const viv_mcmc *m, long stop, const char *dir, const char *dir_sum)
{
    static unsigned char blob[1 << 16];
    long from[3] = {0, stop - 5, stop};
    for (int i = 0; i < 3; i++) {
        size_t n = 0;
        char a[4096], b[4096];
        if (viv_mcmc_export_chain(m, 1, from[i], blob, sizeof blob, &n) != VIV_OK)
            return 1;
        snprintf(a, sizeof a, "%s/chain1-%ld-from-%ld", dir, stop, from[i]);
        snprintf(b, sizeof b, "%s/chain1-%ld-from-%ld", dir_sum, stop, from[i]);
        FILE *f = fopen(a, "wb"), *g = fopen(b, "wb");
        if (!f || !g)
            return 1;
        fwrite(blob, 1, n, f);
        fwrite(blob, 1, n - 8, g);
        if (fclose(f) != 0 || fclose(g) != 0)
            return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 3 && argc != 5)
        return 2;
    for (long stop = 10; stop <= 30; stop += 10) {
        char tmp[] = "mkseeds.ckpt", a[4096], b[4096];
        long s = stop;
        viv_mcmc *m = ckpt_config(tmp);
        viv_mcmc_set_progress(m, stop_at, &s);
        if (viv_mcmc_run(m) != VIV_MCMC_STOPPED)
            return 1;
        if (argc == 5 && chain_seeds(m, stop, argv[3], argv[4]))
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
