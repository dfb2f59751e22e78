/* Checkpoints: the complete state of every chain (position, counters,
 * adaptation, proposal factor, the raw bytes of its random stream and its
 * samples so far), tagged with a hash of the configuration and closed by a
 * checksum, so that a checkpoint of another configuration or a truncated
 * one is recognised and refused. */
#include <stdlib.h>
#include <string.h>

#include "mcmc_impl.h"

static const char MAGIC[8] = {'V', 'I', 'V', 'M', 'C', 'M', 'C', '1'};

/* FNV-1a, 64 bit. */
static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++)
        h = (h ^ b[i]) * 0x100000001B3ULL;
    return h;
}
#define FNV_INIT 0xCBF29CE484222325ULL

uint64_t vivp_mcmc_config_hash(const viv_mcmc *m)
{
    int d = m->d;
    uint64_t h = fnv(FNV_INIT, &d, sizeof d);
    for (int i = 0; i < d; i++) { /* field by field: names and structs have slack */
        const viv_prior *p = &m->prior[i];
        h = fnv(h, m->names[i], strlen(m->names[i]) + 1);
        h = fnv(fnv(fnv(h, &p->kind, sizeof p->kind), &p->a, sizeof p->a), &p->b, sizeof p->b);
    }
    h = fnv(h, &m->target, sizeof m->target);
    if (m->target == TARGET_GAUSSIAN) {
        h = fnv(h, &m->gauss.n, sizeof m->gauss.n);
        h = fnv(h, m->gauss.obs, sizeof *m->gauss.obs * m->gauss.n);
        h = fnv(h, m->gauss.group, sizeof *m->gauss.group * m->gauss.n);
        h = fnv(h, m->gauss.inv2s2, sizeof *m->gauss.inv2s2 * m->gauss.ngroups);
    }
    int screening = m->screen != NULL;
    h = fnv(h, &screening, sizeof screening);
    long longs[5] = {m->sampler, m->adapt_start, m->adapt_interval, m->nchains, m->nsamples};
    double dbl[2] = {m->adapt_eps, m->dr_scale};
    h = fnv(h, longs, sizeof longs);
    h = fnv(h, dbl, sizeof dbl);
    h = fnv(h, &m->seed, sizeof m->seed);
    if (m->cov0)
        h = fnv(h, m->cov0, sizeof *m->cov0 * d * d);
    for (int k = 0; k < m->nchains; k++)
        if (m->start_set[k])
            h = fnv(fnv(h, &k, sizeof k), m->starts + (size_t)k * d, sizeof(double) * d);
    return h;
}

/* ---------------------------------------------------------------- writing */

typedef struct {
    FILE *f;
    uint64_t h;
    int bad;
} sink;

static void put(sink *s, const void *p, size_t n)
{
    s->h = fnv(s->h, p, n);
    if (fwrite(p, 1, n, s->f) != n)
        s->bad = 1;
}

static int ckpt_writer(FILE *f, const void *ctx)
{
    const viv_mcmc *m = ctx;
    size_t d = (size_t)m->d;
    sink s = {f, FNV_INIT, 0};
    uint64_t hash = vivp_mcmc_config_hash(m);
    long done = m->done;
    put(&s, MAGIC, sizeof MAGIC);
    put(&s, &hash, sizeof hash);
    put(&s, &done, sizeof done);
    for (int k = 0; k < m->nchains; k++) {
        const viv_chain *c = &m->chains[k];
        uint64_t rsize = gsl_rng_size(c->rng);
        put(&s, &c->s, sizeof c->s);
        put(&s, c->x, sizeof *c->x * d);
        put(&s, c->mean, sizeof *c->mean * d);
        put(&s, c->cov, sizeof *c->cov * d * d);
        put(&s, c->chol, sizeof *c->chol * d * d);
        put(&s, &rsize, sizeof rsize);
        put(&s, gsl_rng_state(c->rng), rsize);
        put(&s, c->samples, sizeof *c->samples * (d + 1) * (size_t)done);
    }
    uint64_t sum = s.h;
    put(&s, &sum, sizeof sum);
    return s.bad ? -1 : 0;
}

int vivp_checkpoint_write(viv_mcmc *m)
{
    return vivp_write_atomic(m->err, m->ckpt_path, ckpt_writer, m);
}

/* ---------------------------------------------------------------- reading */

typedef struct {
    const unsigned char *p;
    size_t left;
} source;

static int take(source *s, void *dst, size_t n)
{
    if (n > s->left)
        return -1;
    memcpy(dst, s->p, n);
    s->p += n;
    s->left -= n;
    return 0;
}

static int read_file(char *err, const char *path, unsigned char **buf, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return vivp_fail(err, VIV_EIO, "cannot open checkpoint %s", path);
    size_t cap = 1 << 16, n = 0;
    unsigned char *b = vivp_malloc(cap);
    while (b) {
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
    if (bad) {
        free(b);
        return vivp_fail(err, VIV_EIO, "cannot read checkpoint %s", path);
    }
    *buf = b;
    *len = n;
    return VIV_OK;
}

/* The chains' state from the body (after the header) into c. */
static int take_chains(const viv_mcmc *m, source *s, viv_chain *c, long done)
{
    size_t d = (size_t)m->d;
    for (int k = 0; k < m->nchains; k++) {
        viv_chain *ck = &c[k];
        uint64_t rsize = 0;
        if (take(s, &ck->s, sizeof ck->s) || take(s, ck->x, sizeof(double) * d) ||
            take(s, ck->mean, sizeof(double) * d) || take(s, ck->cov, sizeof(double) * d * d) ||
            take(s, ck->chol, sizeof(double) * d * d) || take(s, &rsize, sizeof rsize) ||
            rsize != gsl_rng_size(ck->rng) || take(s, gsl_rng_state(ck->rng), rsize) ||
            take(s, ck->samples, sizeof(double) * (d + 1) * (size_t)done))
            return -1;
    }
    return s->left == sizeof(uint64_t) ? 0 : -1;
}

static int parse(viv_mcmc *m, const char *path, const unsigned char *buf, size_t len, viv_chain *c,
                 long *done)
{
    source s = {buf, len};
    char magic[sizeof MAGIC];
    uint64_t hash, sum;
    if (take(&s, magic, sizeof magic) || memcmp(magic, MAGIC, sizeof MAGIC) != 0)
        return vivp_fail(m->err, VIV_EFORMAT, "%s is not a libviv MCMC checkpoint", path);
    if (len < sizeof MAGIC + 3 * sizeof(uint64_t))
        return vivp_fail(m->err, VIV_EFORMAT, "checkpoint %s is truncated", path);
    memcpy(&sum, buf + len - sizeof sum, sizeof sum);
    if (fnv(FNV_INIT, buf, len - sizeof sum) != sum)
        return vivp_fail(m->err, VIV_EFORMAT, "checkpoint %s is truncated or damaged", path);
    take(&s, &hash, sizeof hash);
    take(&s, done, sizeof *done);
    if (hash != vivp_mcmc_config_hash(m))
        return vivp_fail(m->err, VIV_EINVAL,
                        "checkpoint %s was written by a different configuration", path);
    if (*done < 1 || *done > m->nsamples || take_chains(m, &s, c, *done) != 0)
        return vivp_fail(m->err, VIV_EFORMAT, "checkpoint %s is damaged", path);
    return VIV_OK;
}

int vivp_checkpoint_read(viv_mcmc *m, const char *path)
{
    unsigned char *buf = NULL;
    size_t len = 0;
    int rc = read_file(m->err, path, &buf, &len);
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
