/* Chain blobs: one chain's complete state and some of its samples in a
 * buffer (viv_mcmc_export_chain), installed on another handle of the same
 * configuration (viv_mcmc_import_chain), so that a host can advance chains
 * elsewhere -- another process, another machine of the same type -- and
 * bring them back bit for bit.  Layout, native byte order:
 *
 *   magic "VIVCHAIN" (8), format version (u64, 1), configuration hash (u64,
 *   the checkpoint's), chain index, d, from, count (i64 each);
 *   the chain's state as a checkpoint stores it (chain_state.c);
 *   the fatal status (i64, 0 or VIV_EBUDGET), its message and the last
 *   failure reason (VIV_ERRMSG_SIZE bytes each, NUL-terminated);
 *   samples [from, count), (d + 1) doubles each (logpost, theta);
 *   FNV-1a 64 of every byte before it.
 *
 * The import checks every field with the checkpoint reader's own checks
 * (chain_state.c) before anything is installed. */
#include <stdlib.h>
#include <string.h>

#include "mcmc_impl.h"

static const char MAGIC[8] = {'V', 'I', 'V', 'C', 'H', 'A', 'I', 'N'};
enum { VERSION = 1 };
#define HEADER_SIZE (sizeof MAGIC + 6 * sizeof(uint64_t))
#define TAIL_SIZE (sizeof(int64_t) + 2 * VIV_ERRMSG_SIZE)

/* The blob of a chain of m with samples [from, count). */
static size_t blob_size(const viv_mcmc *m, long from, long count)
{
    return HEADER_SIZE + vivp_state_size(m) + TAIL_SIZE +
           sizeof(double) * ((size_t)m->d + 1) * (size_t)(count - from) + sizeof(uint64_t);
}

/* A message field: the text, then zeros (what follows a message's end in
 * its buffer was never written, and must not reach the blob). */
static void put_message(vivp_sink *s, const char msg[VIV_ERRMSG_SIZE])
{
    char padded[VIV_ERRMSG_SIZE] = "";
    memcpy(padded, msg, strnlen(msg, sizeof padded - 1));
    vivp_put(s, padded, sizeof padded);
}

int viv_mcmc_export_chain(const viv_mcmc *m, int chain, long from, void *buf, size_t size,
                          size_t *needed)
{
    if (!m || (!buf && !needed))
        return vivp_fail_null(NULL, __func__, m ? "needed" : "m");
    if (chain < 0 || chain >= m->nchains)
        return vivp_fail(NULL, VIV_EINVAL, "%s: chain %d outside 0..%d", __func__, chain,
                         m->nchains - 1);
    const viv_chain *c = m->chains ? &m->chains[chain] : NULL;
    if (!c || c->count < 1)
        return vivp_fail(NULL, VIV_ESTATE, "%s: chain %d has no iterations yet: run or import "
                         "it first", __func__, chain);
    if (from < c->first || from > c->count)
        return vivp_fail(NULL, VIV_EINVAL, "%s: from = %ld outside %ld..%ld, the iterations "
                         "chain %d holds", __func__, from, c->first, c->count, chain);
    size_t need = blob_size(m, from, c->count);
    if (needed)
        *needed = need;
    if (!buf)
        return VIV_OK;
    if (size < need)
        return vivp_fail(NULL, VIV_EINVAL, "%s: size = %zu below the %zu bytes needed", __func__,
                         size, need);
    size_t d = (size_t)m->d;
    vivp_sink s = {NULL, buf, VIVP_FNV_INIT, 0};
    uint64_t version = VERSION, hash = vivp_mcmc_config_hash(m);
    int64_t head[4] = {chain, m->d, from, c->count}, fatal = c->fatal;
    vivp_put(&s, MAGIC, sizeof MAGIC);
    vivp_put(&s, &version, sizeof version);
    vivp_put(&s, &hash, sizeof hash);
    vivp_put(&s, head, sizeof head);
    vivp_state_put(&s, m, c);
    vivp_put(&s, &fatal, sizeof fatal);
    put_message(&s, c->fatal_msg);
    put_message(&s, c->why);
    vivp_put(&s, c->samples + (size_t)from * (d + 1),
             sizeof(double) * (d + 1) * (size_t)(c->count - from));
    uint64_t sum = s.h;
    vivp_put(&s, &sum, sizeof sum);
    return VIV_OK;
}

/* What a blob says besides its state and samples. */
typedef struct {
    long from, count;
    int fatal;
    char fatal_msg[VIV_ERRMSG_SIZE], why[VIV_ERRMSG_SIZE];
    const unsigned char *samples; /* (count - from) rows, not aligned */
} blob_info;

static int bad(viv_mcmc *m, int chain, const char *what)
{
    return vivp_fail(m->err, VIV_EFORMAT, "viv_mcmc_import_chain: chain %d: bad %s", chain, what);
}

/* The header checked, then the checksum, then every field read into t (the
 * state) and b; a is scratch for the checks. */
static int parse(viv_mcmc *m, int chain, const unsigned char *buf, size_t size, viv_chain *t,
                 blob_info *b, double *a)
{
    const char *fn = "viv_mcmc_import_chain";
    vivp_source s = {buf, size};
    char magic[sizeof MAGIC];
    uint64_t version, hash, sum;
    int64_t head[4], fatal;
    if (vivp_take(&s, magic, sizeof magic) || memcmp(magic, MAGIC, sizeof MAGIC) != 0)
        return vivp_fail(m->err, VIV_EFORMAT, "%s: not a libviv chain (viv_mcmc_export_chain)",
                         fn);
    if (size < HEADER_SIZE + sizeof sum)
        return vivp_fail(m->err, VIV_EFORMAT, "%s: the chain is truncated", fn);
    vivp_take(&s, &version, sizeof version);
    if (version != VERSION)
        return vivp_fail(m->err, VIV_EFORMAT, "%s: chain format %llu, this library reads %d", fn,
                         (unsigned long long)version, VERSION);
    memcpy(&sum, buf + size - sizeof sum, sizeof sum);
    if (vivp_fnv(VIVP_FNV_INIT, buf, size - sizeof sum) != sum)
        return vivp_fail(m->err, VIV_EFORMAT, "%s: the chain is truncated or damaged", fn);
    vivp_take(&s, &hash, sizeof hash);
    vivp_take(&s, head, sizeof head);
    if (hash != vivp_mcmc_config_hash(m))
        return vivp_fail(m->err, VIV_EINVAL,
                         "%s: the chain was exported by a different configuration", fn);
    if (head[0] != chain)
        return vivp_fail(m->err, VIV_EINVAL, "%s: the blob holds chain %lld, not chain %d", fn,
                         (long long)head[0], chain);
    if (head[1] != m->d)
        return bad(m, chain, "dimension");
    if (head[3] < 1 || head[3] > m->nsamples)
        return bad(m, chain, "iteration count");
    if (head[2] < 0 || head[2] > head[3])
        return bad(m, chain, "sample range");
    b->from = (long)head[2];
    b->count = (long)head[3];
    if (size != blob_size(m, b->from, b->count))
        return bad(m, chain, "length");
    const char *what = vivp_state_take(&s, m, t);
    if (what)
        return bad(m, chain, what);
    vivp_take(&s, &fatal, sizeof fatal);
    vivp_take(&s, b->fatal_msg, sizeof b->fatal_msg);
    vivp_take(&s, b->why, sizeof b->why);
    b->samples = s.p;
    if ((what = vivp_state_bad(m, t, b->count, a)) != NULL)
        return bad(m, chain, what);
    if (fatal != 0 && fatal != VIV_EBUDGET)
        return bad(m, chain, "fatal status");
    b->fatal = (int)fatal;
    if (!memchr(b->fatal_msg, '\0', sizeof b->fatal_msg))
        return bad(m, chain, "fatal message");
    if (!memchr(b->why, '\0', sizeof b->why))
        return bad(m, chain, "failure reason");
    size_t row = sizeof(double) * ((size_t)m->d + 1);
    for (long i = 0; i < b->count - b->from; i++) {
        memcpy(a, b->samples + (size_t)i * row, row); /* aligned, into the scratch */
        if ((what = vivp_sample_bad(m, a)) != NULL)
            return bad(m, chain, what);
    }
    return VIV_OK;
}

/* Chain c takes the state of t (pointers swapped: t then frees c's old
 * arrays) and the blob's samples. */
static void install(viv_mcmc *m, viv_chain *c, viv_chain *t, const blob_info *b)
{
    size_t d = (size_t)m->d;
    double *x = c->x, *mean = c->mean, *cov = c->cov, *chol = c->chol;
    gsl_rng *rng = c->rng;
    c->x = t->x, c->mean = t->mean, c->cov = t->cov, c->chol = t->chol, c->rng = t->rng;
    t->x = x, t->mean = mean, t->cov = cov, t->chol = chol, t->rng = rng;
    c->s = t->s;
    c->fatal = b->fatal;
    memcpy(c->fatal_msg, b->fatal_msg, sizeof c->fatal_msg);
    memcpy(c->why, b->why, sizeof c->why);
    memcpy(c->samples + (size_t)b->from * (d + 1), b->samples,
           sizeof(double) * (d + 1) * (size_t)(b->count - b->from));
    long first = b->from <= c->count ? (c->first < b->from ? c->first : b->from) : b->from;
    c->first = first;
    c->count = b->count;
    vivp_chains_update_done(m);
}

int viv_mcmc_import_chain(viv_mcmc *m, int chain, const void *buf, size_t size)
{
    if (!m || !buf)
        return vivp_fail_null(m ? m->err : NULL, __func__, m ? "buf" : "m");
    if (chain < 0 || chain >= m->nchains)
        return vivp_fail(m->err, VIV_EINVAL, "%s: chain %d outside 0..%d", __func__, chain,
                         m->nchains - 1);
    size_t d = (size_t)m->d;
    viv_chain *t = vivp_calloc(1, sizeof *t);
    double *a = vivp_malloc(sizeof *a * (3 * d * d + d + 1));
    blob_info b;
    int rc = t && a && vivp_chain_alloc_state(m, t) == 0
                 ? VIV_OK
                 : vivp_fail(m->err, VIV_ENOMEM, "%s: out of memory for chain %d", __func__,
                             chain);
    if (rc == 0)
        rc = parse(m, chain, buf, size, t, &b, a);
    if (rc == 0)
        rc = vivp_chains_ensure(m);
    if (rc == 0)
        install(m, &m->chains[chain], t, &b);
    vivp_chains_destroy(t, 1);
    free(a);
    return rc;
}
