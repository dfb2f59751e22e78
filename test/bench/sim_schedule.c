/* sim_schedule (make scaling, docs/scaling.md): the makespan and efficiency
 * of a set of task costs on P ranks, under static and dynamic scheduling.
 *
 * Input (files named on the command line, or stdin): lines
 *     case,NAME,POLL,TITLE         a new case
 *     task,BATCH,COST,COUNT[,...]  COUNT tasks of COST seconds in batch BATCH
 * and `#` comments.  Batches are barriers: batch b + 1 starts when every
 * task of batch b is done (a viv_mpi_sgc_run batch, a viv_mpi_mcmc_run
 * block); the tasks of a batch are handed out in the order given.  POLL
 * is when rank 0 takes in results while it runs a task of its own:
 * `task` (only between its tasks, as in the sweep, the collocation and
 * viv_mpi_mcmc_run_many) or `often` (continuously: viv_mpi_mcmc_run polls
 * every 4 iterations).
 *
 * For each P (default 1, 2, 8, 64, 1024; --ranks LIST) and case:
 *  - static round-robin: task i of a batch on rank i mod P;
 *  - static blocks: the batch cut in P contiguous runs of tasks, as even
 *    in number as can be;
 *  - farm: lib/mpi/farm.c's dynamic schedule, event by event: rank 0 first
 *    gives every other rank (in rank order) two tasks while more tasks are
 *    left than ranks, else one; then runs the next task itself whenever it
 *    is free, but from 32 ranks on, in the last round (no more tasks left
 *    than ranks), only when its tasks poll `often` or for the very last
 *    task, serving the others otherwise; each result it takes in (at once when it waits, when it
 *    polls otherwise) tops the ranks up again in rank order; a rank runs
 *    its tasks in the order received, back to back;
 *  - bound: max(work / P, longest task) per batch, no schedule does better.
 * Communication is free (a message costs no time); efficiency is total
 * work / (P * makespan).  Efficiencies do not change when every cost is
 * scaled by one factor. */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    char name[64], title[256];
    int poll_often;
    size_t n, cap;
    double *cost;
    int *batch;
} simcase;

static int grow(simcase *c)
{
    if (c->n < c->cap)
        return 0;
    size_t cap = c->cap ? 2 * c->cap : 256;
    double *cost = realloc(c->cost, cap * sizeof *cost);
    if (!cost)
        return -1;
    c->cost = cost;
    int *batch = realloc(c->batch, cap * sizeof *batch);
    if (!batch)
        return -1;
    c->batch = batch;
    c->cap = cap;
    return 0;
}

/* ------------------------------------------------------------ schedules */

static double sum(const double *c, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += c[i];
    return s;
}

static double bound(const double *c, size_t n, int p)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        m = c[i] > m ? c[i] : m;
    double w = sum(c, n) / p;
    return w > m ? w : m;
}

/* Static: load[r] of every rank, the makespan their maximum. */
static double static_span(const double *c, size_t n, int p, int blocks, double *load)
{
    for (int r = 0; r < p; r++)
        load[r] = 0;
    for (size_t i = 0; i < n; i++) {
        /* blocks: task i on the rank whose share [r n / p, (r + 1) n / p) holds it */
        int r = blocks ? (int)((i * (size_t)p) / n) : (int)(i % (size_t)p);
        /* the floor of i p / n gives shares that differ by at most one task */
        load[r] += c[i];
    }
    double m = 0;
    for (int r = 0; r < p; r++)
        m = load[r] > m ? load[r] : m;
    return m;
}

/* The farm's state over one batch. */
typedef struct {
    const double *c;
    size_t n, next, done;
    int p;
    int *held;
    double *free_at;  /* when each worker is through the tasks it holds */
    double (*fin)[2]; /* the finishing times of the (at most 2) tasks each holds */
} farm;

static int wanted(const farm *f) { return f->n - f->next > (size_t)f->p ? 2 : 1; }

static void assign(farm *f, int r, double at)
{
    double start = f->free_at[r] > at ? f->free_at[r] : at;
    f->free_at[r] = start + f->c[f->next++];
    f->fin[r][f->held[r]++] = f->free_at[r];
}

static void top_up(farm *f, double at)
{
    for (int r = 1; r < f->p; r++)
        while (f->next < f->n && f->held[r] < wanted(f))
            assign(f, r, at);
}

/* The worker whose first held task finishes first, -1 when none holds one. */
static int earliest(const farm *f)
{
    int best = -1;
    for (int r = 1; r < f->p; r++)
        if (f->held[r] && (best < 0 || f->fin[r][0] < f->fin[best][0]))
            best = r;
    return best;
}

static void take(farm *f, int r, double at)
{
    f->fin[r][0] = f->fin[r][1];
    f->held[r]--;
    f->done++;
    top_up(f, at);
}

static double farm_span(const double *c, size_t n, int p, int often, int *held, double *free_at,
                        double (*fin)[2])
{
    if (p == 1)
        return sum(c, n);
    farm f = {c, n, 0, 0, p, held, free_at, fin};
    for (int r = 0; r < p; r++)
        held[r] = 0, free_at[r] = 0;
    double now = 0;
    int r;
    top_up(&f, now);
    while (f.done < f.next || f.next < f.n) {
        while ((r = earliest(&f)) >= 0 && f.fin[r][0] <= now)
            take(&f, r, now);
        /* farm.c's work_here: rank 0 runs the next task itself when its
         * tasks poll, below 32 ranks, while more are left than ranks, when
         * it is the last one, or when none is out. */
        if (f.next < f.n && (often || p < 32 || f.n - f.next > (size_t)p || f.n - f.next == 1 ||
                            f.done == f.next)) {
            double end = now + c[f.next++];
            while (often && (r = earliest(&f)) >= 0 && f.fin[r][0] <= end)
                take(&f, r, f.fin[r][0] > now ? f.fin[r][0] : now);
            now = end;
            f.done++;
        } else if (f.done < f.next) {
            r = earliest(&f);
            now = f.fin[r][0] > now ? f.fin[r][0] : now;
            take(&f, r, now);
        }
    }
    return now;
}

/* ------------------------------------------------------------ a case */

enum { RR, BLOCKS, FARM, BOUND, NSCHED };

static int simulate(const simcase *c, const int *ranks, int nranks)
{
    int maxp = 1;
    for (int k = 0; k < nranks; k++)
        maxp = ranks[k] > maxp ? ranks[k] : maxp;
    double *load = malloc((size_t)maxp * sizeof *load);
    double *free_at = malloc((size_t)maxp * sizeof *free_at);
    double (*fin)[2] = malloc((size_t)maxp * sizeof *fin);
    int *held = malloc((size_t)maxp * sizeof *held);
    if (!load || !free_at || !fin || !held) {
        fprintf(stderr, "sim_schedule: out of memory\n");
        return 1;
    }
    size_t nb = 0, largest = 0, smallest = c->n;
    double longest = 0;
    for (size_t i = 0; i < c->n;) {
        size_t j = i;
        while (j < c->n && c->batch[j] == c->batch[i])
            j++;
        nb++;
        largest = j - i > largest ? j - i : largest;
        smallest = j - i < smallest ? j - i : smallest;
        i = j;
    }
    for (size_t i = 0; i < c->n; i++)
        longest = c->cost[i] > longest ? c->cost[i] : longest;
    double work = sum(c->cost, c->n);
    printf("\n%s: %s\n", c->name, c->title);
    printf("%zu tasks in %zu batch%s (%zu ... %zu tasks each), work %.6g s, longest task "
           "%.4g s, mean %.4g s; rank 0 polls %s\n",
           c->n, nb, nb == 1 ? "" : "es", smallest, largest, work, longest,
           c->n ? work / (double)c->n : 0.0, c->poll_often ? "often" : "between its tasks");
    printf("| ranks | round-robin | blocks | farm | bound | farm makespan [s] |\n");
    printf("|---:|---:|---:|---:|---:|---:|\n");
    for (int k = 0; k < nranks; k++) {
        int p = ranks[k];
        double span[NSCHED] = {0, 0, 0, 0};
        for (size_t i = 0; i < c->n;) {
            size_t j = i;
            while (j < c->n && c->batch[j] == c->batch[i])
                j++;
            span[RR] += static_span(c->cost + i, j - i, p, 0, load);
            span[BLOCKS] += static_span(c->cost + i, j - i, p, 1, load);
            span[FARM] += farm_span(c->cost + i, j - i, p, c->poll_often, held, free_at, fin);
            span[BOUND] += bound(c->cost + i, j - i, p);
            i = j;
        }
        printf("| %d |", p);
        for (int s = 0; s < NSCHED; s++)
            printf(" %.3f |", span[s] > 0 ? work / (p * span[s]) : 1.0);
        printf(" %.4g |\n", span[FARM]);
    }
    free(load);
    free(free_at);
    free(fin);
    free(held);
    return 0;
}

/* ------------------------------------------------------------ input */

/* The next comma-separated field of *s (modified in place), or NULL. */
static char *field(char **s)
{
    if (!*s)
        return NULL;
    char *f = *s, *comma = strchr(f, ',');
    if (comma) {
        *comma = '\0';
        *s = comma + 1;
    } else {
        *s = NULL;
    }
    return f;
}

static int read_cases(FILE *fp, const char *path, simcase **cases, size_t *ncases)
{
    char line[1024];
    long lineno = 0;
    while (fgets(line, sizeof line, fp)) {
        lineno++;
        line[strcspn(line, "\r\n")] = '\0';
        char *s = line;
        while (isspace((unsigned char)*s))
            s++;
        if (!*s || *s == '#')
            continue;
        char *kind = field(&s);
        if (!strcmp(kind, "case")) {
            char *name = field(&s), *poll = field(&s), *title = s ? s : "";
            simcase *grown = realloc(*cases, (*ncases + 1) * sizeof **cases);
            if (!grown || !name || !poll || (strcmp(poll, "task") && strcmp(poll, "often"))) {
                fprintf(stderr, "%s:%ld: expected case,NAME,task|often,TITLE\n", path, lineno);
                free(grown ? grown : *cases);
                *cases = NULL;
                return 1;
            }
            *cases = grown;
            simcase *c = &grown[(*ncases)++];
            memset(c, 0, sizeof *c);
            snprintf(c->name, sizeof c->name, "%s", name);
            snprintf(c->title, sizeof c->title, "%s", title);
            c->poll_often = !strcmp(poll, "often");
        } else if (!strcmp(kind, "task")) {
            char *b = field(&s), *cost = field(&s), *count = field(&s), *end;
            double v = cost ? strtod(cost, &end) : -1;
            long k = count ? strtol(count, NULL, 10) : 1, bi = b ? strtol(b, NULL, 10) : 0;
            if (!*ncases || !cost || v < 0 || k < 1) {
                fprintf(stderr, "%s:%ld: expected task,BATCH,COST,COUNT after a case line\n",
                        path, lineno);
                return 1;
            }
            simcase *c = &(*cases)[*ncases - 1];
            for (long i = 0; i < k; i++) {
                if (grow(c)) {
                    fprintf(stderr, "sim_schedule: out of memory\n");
                    return 1;
                }
                c->cost[c->n] = v;
                c->batch[c->n++] = (int)bi;
            }
        } else {
            fprintf(stderr, "%s:%ld: unknown line '%s'\n", path, lineno, kind);
            return 1;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    int ranks[32] = {1, 2, 8, 64, 1024}, nranks = 5, rc = 0;
    simcase *cases = NULL;
    size_t ncases = 0;
    int files = 0;
    for (int i = 1; i < argc && !rc; i++) {
        if (!strcmp(argv[i], "--ranks") && i + 1 < argc) {
            nranks = 0;
            for (char *s = argv[++i], *f; (f = field(&s)) && nranks < 32;)
                if ((ranks[nranks] = atoi(f)) >= 1)
                    nranks++;
            continue;
        }
        FILE *fp = fopen(argv[i], "r");
        if (!fp) {
            perror(argv[i]);
            return 1;
        }
        rc = read_cases(fp, argv[i], &cases, &ncases);
        fclose(fp);
        files++;
    }
    if (!files && !rc)
        rc = read_cases(stdin, "stdin", &cases, &ncases);
    for (size_t k = 0; k < ncases && !rc; k++)
        rc = simulate(&cases[k], ranks, nranks);
    for (size_t k = 0; k < ncases; k++) {
        free(cases[k].cost);
        free(cases[k].batch);
    }
    free(cases);
    return rc;
}
