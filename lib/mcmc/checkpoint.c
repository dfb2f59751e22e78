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

static uint64_t config_hash(const viv_mcmc *m)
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
    uint64_t hash = config_hash(m);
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
    return vivp_write_file(m->err, m->ckpt_path, ckpt_writer, m);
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

/* The longest checkpoint of m's configuration (all its samples done): a
 * longer file is refused before it is read whole (a crafted or wrong path,
 * /dev/zero, must not exhaust the memory). */
static size_t longest(const viv_mcmc *m)
{
    size_t d = (size_t)m->d, rsize = sizeof(uint64_t) + gsl_rng_mt19937->size;
    size_t chain = sizeof(viv_chain_scalars) + sizeof(double) * (2 * d + 2 * d * d) + rsize +
                   sizeof(double) * (d + 1) * (size_t)m->nsamples;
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

/* The layout of GSL's mt19937 state (gsl/rng/mt.c), checked against
 * gsl_rng_size before use: a crafted index outside 0..624 makes GSL read
 * and write outside the state. */
enum { MT_N = 624 };
typedef struct {
    unsigned long mt[MT_N];
    int mti;
} mt_state;

/* Whether the generator state is one mt19937 can be in: the index in
 * 0..N, 32-bit words, not the all-zero state (which it never leaves). */
static int rng_ok(const gsl_rng *r)
{
    mt_state st;
    if (gsl_rng_size(r) != sizeof st)
        return 0;
    memcpy(&st, gsl_rng_state(r), sizeof st);
    if (st.mti < 0 || st.mti > MT_N)
        return 0;
    unsigned long any = st.mt[0] & 0x80000000UL;
    for (int i = 0; i < MT_N; i++) {
        if (st.mt[i] > 0xFFFFFFFFUL)
            return 0;
        if (i > 0)
            any |= st.mt[i];
    }
    return any != 0;
}

static int all_finite(const double *x, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!vivp_finite(x[i]))
            return 0;
    return 1;
}

static int in_prior(const viv_mcmc *m, const double *x)
{
    return all_finite(x, (size_t)m->d) && vivp_prior_check(m, x) < 0;
}

/* The counters bounded by what `done` iterations can give (at most two
 * stages, and with screening one exact run besides, per iteration). */
static const char *scalars_bad(const viv_mcmc *m, const viv_chain_scalars *s, long done)
{
    for (int i = 0; i < VIV_MCMC_NCOUNTS; i++)
        if (s->counts[i] < 0 || s->counts[i] > 3 * done)
            return "counters";
    if (s->counts[VIV_MCMC_ACCEPTED1] > s->counts[VIV_MCMC_PROPOSED] ||
        s->counts[VIV_MCMC_PROPOSED2] > s->counts[VIV_MCMC_PROPOSED] ||
        s->counts[VIV_MCMC_ACCEPTED2] > s->counts[VIV_MCMC_PROPOSED2])
        return "counters";
    for (int i = 0; i < VIV_MCMC_NSCREEN; i++)
        if (s->screen[i] < 0 || s->screen[i] > 3 * done)
            return "screening counters";
    if (s->nadapt < 0 || s->nadapt > done)
        return "adaptation count";
    if (!vivp_finite(s->logpost))
        return "log-posterior";
    /* without screening the sampler leaves -Inf there, unused */
    if (m->screen && !vivp_finite(s->logpost_approx))
        return "screening log-posterior";
    return NULL;
}

/* The running covariance (a lower-triangular sum of squared deviations,
 * the upper part zero) finite and, as the sampler uses it, factorable by
 * vivp_cholesky_reg with the sampler's jitter rule; the proposal factor
 * lower triangular with a positive diagonal.  `a` has 3 d*d doubles. */
static const char *cov_bad(const viv_mcmc *m, const viv_chain *c, double *a)
{
    int d = m->d;
    if (!all_finite(c->cov, (size_t)d * d) || !all_finite(c->mean, (size_t)d))
        return "running covariance";
    for (int i = 0; i < d; i++)
        for (int j = 0; j < d; j++) {
            double v = c->cov[i * d + j];
            if (j > i ? v != 0 : i == j && v < 0)
                return "running covariance";
            if (j <= i)
                a[i * d + j] = a[j * d + i] = v;
        }
    if (c->s.nadapt >= 2) {
        /* A coordinate the chain never moved in has a zero row: positive
         * semi-definite, and decoupled from the rest by a unit diagonal. */
        for (int i = 0; i < d; i++) {
            if (a[i * d + i] != 0)
                continue;
            for (int j = 0; j < d; j++)
                if (a[i * d + j] != 0)
                    return "running covariance (not positive semi-definite)";
            a[i * d + i] = 1;
        }
        double *L = a + (size_t)d * d, *scratch = L + (size_t)d * d;
        if (vivp_cholesky_reg(a, d, L, scratch) != 0)
            return "running covariance (not positive semi-definite)";
    }
    for (int i = 0; i < d; i++)
        for (int j = 0; j < d; j++) {
            double v = c->chol[i * d + j];
            if (!vivp_finite(v) || (j > i && v != 0) || (i == j && !(v > 0)))
                return "proposal factor";
        }
    return NULL;
}

/* Every field of chain k read, then checked; on failure the field's name. */
static const char *take_chain(const viv_mcmc *m, source *s, viv_chain *ck, long done, double *a)
{
    size_t d = (size_t)m->d;
    uint64_t rsize = 0;
    if (take(s, &ck->s, sizeof ck->s) || take(s, ck->x, sizeof(double) * d) ||
        take(s, ck->mean, sizeof(double) * d) || take(s, ck->cov, sizeof(double) * d * d) ||
        take(s, ck->chol, sizeof(double) * d * d) || take(s, &rsize, sizeof rsize))
        return "length";
    if (rsize != gsl_rng_size(ck->rng))
        return "random generator state size";
    if (take(s, gsl_rng_state(ck->rng), rsize))
        return "length";
    if (take(s, ck->samples, sizeof(double) * (d + 1) * (size_t)done))
        return "length";
    const char *bad = scalars_bad(m, &ck->s, done);
    if (bad)
        return bad;
    if (!in_prior(m, ck->x))
        return "position (not finite or outside the prior)";
    if ((bad = cov_bad(m, ck, a)) != NULL)
        return bad;
    if (!rng_ok(ck->rng))
        return "random generator state";
    for (long t = 0; t < done; t++) {
        const double *row = ck->samples + (size_t)t * (d + 1);
        if (!vivp_finite(row[0]) || !in_prior(m, row + 1))
            return "samples (not finite or outside the prior)";
    }
    return NULL;
}

/* The chains' state from the body (after the header) into c. */
static int take_chains(viv_mcmc *m, const char *path, source *s, viv_chain *c, long done)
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
    if (hash != config_hash(m))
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
