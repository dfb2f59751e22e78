/* Checkpoints: the complete state of every chain (position, counters,
 * adaptation, proposal factor, the raw bytes of its random stream and its
 * samples so far), tagged with a hash of the configuration and closed by a
 * checksum, so that a checkpoint of another configuration or a truncated
 * one is recognised and refused.  The hash, the bytes of each chain's state
 * and the checks of every field read back are chain_state.c's, shared with
 * the chain blobs of viv_mcmc_export_chain (chain_io.c). */
#include <stdlib.h>
#include <string.h>

#include "mcmc_impl.h"

static const char MAGIC[8] = {'V', 'I', 'V', 'M', 'C', 'M', 'C', '1'};

/* ---------------------------------------------------------------- writing */

static int ckpt_writer(FILE *f, const void *ctx)
{
    const viv_mcmc *m = ctx;
    size_t d = (size_t)m->d;
    vivp_sink s = {f, NULL, VIVP_FNV_INIT, 0};
    uint64_t hash = vivp_mcmc_config_hash(m);
    long done = m->done;
    vivp_put(&s, MAGIC, sizeof MAGIC);
    vivp_put(&s, &hash, sizeof hash);
    vivp_put(&s, &done, sizeof done);
    for (int k = 0; k < m->nchains; k++) {
        const viv_chain *c = &m->chains[k];
        vivp_state_put(&s, m, c);
        vivp_put(&s, c->samples, sizeof *c->samples * (d + 1) * (size_t)done);
    }
    uint64_t sum = s.h;
    vivp_put(&s, &sum, sizeof sum);
    return s.bad ? -1 : 0;
}

int vivp_checkpoint_write(viv_mcmc *m)
{
    return vivp_write_file(m->err, m->ckpt_path, ckpt_writer, m);
}

/* ---------------------------------------------------------------- reading */

/* The longest checkpoint of m's configuration (all its samples done): a
 * longer file is refused before it is read whole (a crafted or wrong path,
 * /dev/zero, must not exhaust the memory). */
static size_t longest(const viv_mcmc *m)
{
    size_t d = (size_t)m->d;
    size_t chain = vivp_state_size(m) + sizeof(double) * (d + 1) * (size_t)m->nsamples;
    return sizeof MAGIC + 3 * sizeof(uint64_t) + (size_t)m->nchains * chain;
}

static int read_file(char *err, const char *path, size_t most, unsigned char **buf, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return vivp_fail(err, VIV_EIO, "cannot open checkpoint %s", path);
    size_t cap = 1 << 16, n = 0;
    unsigned char *b = vivp_malloc(cap);
    while (b && n <= most) {
        n += fread(b + n, 1, cap - n, f);
        if (n < cap)
            break;
        unsigned char *nb = vivp_realloc(b, cap *= 2);
        if (!nb)
            free(b);
        b = nb;
    }
    int bad = ferror(f);
    fclose(f);
    if (!b)
        return vivp_fail(err, VIV_ENOMEM, "out of memory reading checkpoint %s", path);
    if (bad || n > most) {
        free(b);
        return bad ? vivp_fail(err, VIV_EIO, "cannot read checkpoint %s", path)
                   : vivp_fail(err, VIV_EFORMAT, "checkpoint %s: bad length (longer than %zu "
                               "bytes, the most this configuration writes)", path, most);
    }
    *buf = b;
    *len = n;
    return VIV_OK;
}

/* Every field of chain k read, then checked; on failure the field's name. */
static const char *take_chain(const viv_mcmc *m, vivp_source *s, viv_chain *ck, long done,
                              double *a)
{
    size_t d = (size_t)m->d;
    const char *bad = vivp_state_take(s, m, ck);
    if (bad)
        return bad;
    if (vivp_take(s, ck->samples, sizeof(double) * (d + 1) * (size_t)done))
        return "length";
    if ((bad = vivp_state_bad(m, ck, done, a)) != NULL)
        return bad;
    for (long t = 0; t < done && !bad; t++)
        bad = vivp_sample_bad(m, ck->samples + (size_t)t * (d + 1));
    return bad;
}

/* The chains' state from the body (after the header) into c. */
static int take_chains(viv_mcmc *m, const char *path, vivp_source *s, viv_chain *c, long done)
{
    size_t d = (size_t)m->d;
    double *a = vivp_malloc(sizeof *a * 3 * d * d);
    if (!a)
        return vivp_fail(m->err, VIV_ENOMEM, "out of memory checking checkpoint %s", path);
    for (int k = 0; k < m->nchains; k++) {
        const char *bad = take_chain(m, s, &c[k], done, a);
        if (bad) {
            free(a);
            return vivp_fail(m->err, VIV_EFORMAT, "checkpoint %s: chain %d: bad %s", path, k,
                             bad);
        }
    }
    free(a);
    if (s->left != sizeof(uint64_t))
        return vivp_fail(m->err, VIV_EFORMAT, "checkpoint %s: bad length", path);
    return VIV_OK;
}

static int parse(viv_mcmc *m, const char *path, const unsigned char *buf, size_t len, viv_chain *c,
                 long *done)
{
    vivp_source s = {buf, len};
    char magic[sizeof MAGIC];
    uint64_t hash, sum;
    if (vivp_take(&s, magic, sizeof magic) || memcmp(magic, MAGIC, sizeof MAGIC) != 0)
        return vivp_fail(m->err, VIV_EFORMAT, "%s is not a libviv MCMC checkpoint", path);
    if (len < sizeof MAGIC + 3 * sizeof(uint64_t))
        return vivp_fail(m->err, VIV_EFORMAT, "checkpoint %s is truncated", path);
    memcpy(&sum, buf + len - sizeof sum, sizeof sum);
    if (vivp_fnv(VIVP_FNV_INIT, buf, len - sizeof sum) != sum)
        return vivp_fail(m->err, VIV_EFORMAT, "checkpoint %s is truncated or damaged", path);
    vivp_take(&s, &hash, sizeof hash);
    vivp_take(&s, done, sizeof *done);
    if (hash != vivp_mcmc_config_hash(m))
        return vivp_fail(m->err, VIV_EINVAL,
                        "checkpoint %s was written by a different configuration", path);
    if (*done < 1 || *done > m->nsamples)
        return vivp_fail(m->err, VIV_EFORMAT, "checkpoint %s: bad iteration count %ld", path,
                         *done);
    return take_chains(m, path, &s, c, *done);
}

int vivp_checkpoint_read(viv_mcmc *m, const char *path)
{
    unsigned char *buf = NULL;
    size_t len = 0;
    int rc = read_file(m->err, path, longest(m), &buf, &len);
    if (rc != 0)
        return rc;
    viv_chain *c = vivp_chains_alloc(m);
    long done = 0;
    rc = c ? parse(m, path, buf, len, c, &done)
           : vivp_fail(m->err, VIV_ENOMEM, "out of memory for %d chains", m->nchains);
    free(buf);
    if (rc != 0) {
        vivp_chains_destroy(c, m->nchains);
        return rc;
    }
    vivp_chains_install(m, c, done);
    return VIV_OK;
}
