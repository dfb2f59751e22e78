/* CSV output of the samples: streamed block by block while running, and
 * the whole set in chain order after a run (through a temporary file). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcmc_impl.h"

static int write_header(const viv_mcmc *m, FILE *f)
{
    fputs("chain,iter,logpost", f);
    for (int i = 0; i < m->d; i++)
        fprintf(f, ",%s", m->names[i]);
    return fputc('\n', f) == EOF ? -1 : 0;
}

static int write_row(const viv_mcmc *m, FILE *f, int k, long it)
{
    const double *row = m->chains[k].samples + (size_t)it * (m->d + 1);
    fprintf(f, "%d,%ld", k, it);
    for (int i = 0; i <= m->d; i++)
        fprintf(f, ",%.17g", row[i]);
    return fputc('\n', f) == EOF ? -1 : 0;
}

int vivp_output_open(viv_mcmc *m, FILE **f)
{
    *f = fopen(m->out_path, "w");
    if (!*f || write_header(m, *f) != 0) {
        if (*f)
            fclose(*f);
        *f = NULL;
        return vivp_fail(m->err, VIV_EIO, "cannot write the sample stream %s", m->out_path);
    }
    return VIV_OK;
}

/* Rows [from, to) of every chain, chain by chain, flushed so that a killed
 * run keeps them. */
int vivp_output_rows(viv_mcmc *m, FILE *f, long from, long to)
{
    int bad = 0;
    for (int k = 0; k < m->nchains; k++)
        for (long it = from; it < to; it++)
            bad |= write_row(m, f, k, it);
    if (bad || fflush(f) != 0)
        return vivp_fail(m->err, VIV_EIO, "cannot write the sample stream %s",
                        m->out_path);
    return VIV_OK;
}

static int chains_writer(FILE *f, const void *ctx)
{
    const viv_mcmc *m = ctx;
    int bad = write_header(m, f);
    for (int k = 0; k < m->nchains && !bad; k++)
        for (long it = 0; it < m->done && !bad; it++)
            bad = write_row(m, f, k, it);
    return bad;
}

int viv_mcmc_write_chains(const viv_mcmc *m, const char *path)
{
    if (!m || !path)
        return vivp_fail_null(NULL, __func__, m ? "path" : "m");
    int rc = vivp_chains_require_held(m);
    if (rc != 0)
        return rc;
    return vivp_write_file(NULL, path, chains_writer, m); /* const: viv_last_errmsg() only */
}
