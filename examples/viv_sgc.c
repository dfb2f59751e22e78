/* viv sgc: forward UQ of the steady response by sparse-grid collocation;
 * viv surrogate eval: a saved surrogate at points read from stdin. */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "viv_sgc.h"

/* Adaptive runs: the deepest 1-D level and the default point budget. */
#define MAX_LEVEL_DIMENSION 8
#define MAX_LEVEL_SURPLUS 12
#define DEFAULT_BUDGET 1000
#define DEFAULT_LEVEL 3
#define LEVEL_UNSET LONG_MIN

static const char *const adapt_names[] = {"dimension", "surplus", NULL};

/* ---------------------------------------------------------------- the UQ */

static int setup_grid(const char *cmd, const viv_uq *uq, const viv_model *m, long budget,
                      viv_sgc **out)
{
    viv_sgc *s;
    if (viv_sgc_grid_new(&s, uq->n, VIV_NMEASURES))
        return viv_cli_fail(cmd, "out of memory");
    int rc = viv_sgc_set_budget(s, (size_t)budget);
    for (int i = 0; rc == 0 && i < uq->n; i++) {
        double nominal;
        viv_model_get(m, uq->names[i], &nominal);
        rc = viv_sgc_set_input_relative(s, i, nominal, uq->delta[i]);
    }
    if (rc == 0)
        rc = uq->grid == VIV_UQ_LEVEL
                 ? viv_sgc_grid_isotropic(s, VIV_SGC_RULE_CLENSHAW_CURTIS, (int)uq->level)
             : uq->grid == VIV_UQ_DIMENSION
                 ? viv_sgc_grid_adapt_dimension(s, uq->tol, MAX_LEVEL_DIMENSION)
                 : viv_sgc_grid_adapt_surplus(s, uq->tol, MAX_LEVEL_SURPLUS);
    if (rc) {
        viv_cli_fail(cmd, "%s", viv_sgc_errmsg(s));
        viv_sgc_grid_free(s);
        return VIV_CLI_FAIL;
    }
    *out = s;
    return VIV_CLI_OK;
}

static void collect(viv_sgc *s, viv_uq_result *res)
{
    double var[VIV_NMEASURES];
    viv_sgc_mean(s, res->mean);
    viv_sgc_variance(s, var);
    viv_sgc_sobol(s, res->s1, res->st);
    viv_sgc_grid_size(s, &res->points);
    viv_sgc_grid_status(s, &res->status);
    for (int k = 0; k < VIV_NMEASURES; k++)
        res->sd[k] = sqrt(var[k]);
}

/* viv sgc: an adaptive run that stopped short of its tolerance says so.
 * (The study's screening documents its budget stops instead.) */
static void report_stop(const char *cmd, const viv_uq_result *res)
{
    if (res->status == VIV_SGC_MAX_LEVEL || res->status == VIV_SGC_BUDGET)
        fprintf(stderr, "viv %s: at ur = %g the adaptive run stopped at the %s before reaching "
                        "--tol\n",
                cmd, res->ur, res->status == VIV_SGC_BUDGET ? "budget" : "maximum level");
}

static int run_uq(const char *cmd, const viv_uq *uq, const viv_model *model,
                  const viv_response *response, double ur, long budget, viv_uq_result *res,
                  viv_sgc **keep)
{
    viv_model *m = NULL;
    viv_sgc_model *ctx = NULL;
    viv_sgc *s = NULL;
    char err[256];
    int rc = VIV_CLI_OK;
    if (viv_model_copy(&m, model) || viv_model_set_ur(m, ur))
        rc = viv_cli_fail(cmd, "at ur = %g: %s", ur, m ? viv_model_errmsg(m) : "out of memory");
    if (rc == VIV_CLI_OK && viv_sgc_model_new(&ctx, m, response, uq->n, uq->names, err,
                                              sizeof err))
        rc = viv_cli_fail(cmd, "%s", err);
    if (rc == VIV_CLI_OK)
        rc = setup_grid(cmd, uq, m, budget, &s);
    if (rc == VIV_CLI_OK && viv_sgc_run(s, viv_sgc_model_point, ctx, VIV_SGC_THREAD_SAFE))
        rc = viv_cli_fail(cmd, "at ur = %g: %s", ur, viv_sgc_errmsg(s));
    if (rc == VIV_CLI_OK) {
        res->ur = ur;
        collect(s, res);
    }
    if (rc == VIV_CLI_OK && keep) {
        *keep = s;
        s = NULL;
    }
    viv_sgc_grid_free(s);
    viv_sgc_model_free(ctx);
    viv_model_free(m);
    return rc;
}

int viv_uq_at(const char *cmd, const viv_uq *uq, const viv_model *model,
              const viv_response *response, double ur, viv_uq_result *res, viv_sgc **keep)
{
    return run_uq(cmd, uq, model, response, ur, uq->budget > 0 ? uq->budget : DEFAULT_BUDGET,
                  res, keep);
}

void viv_uq_header(FILE *fp, const viv_uq *uq)
{
    fputs("ur,measure,mean,sd,points", fp);
    for (int i = 0; i < uq->n; i++)
        fprintf(fp, ",S1_%s", uq->names[i]);
    for (int i = 0; i < uq->n; i++)
        fprintf(fp, ",ST_%s", uq->names[i]);
    fputc('\n', fp);
}

void viv_uq_rows(FILE *fp, const viv_uq *uq, const viv_uq_result *res)
{
    for (int k = 0; k < VIV_NMEASURES; k++) {
        viv_cli_csv_number(fp, res->ur, 1);
        fprintf(fp, ",%s", viv_measure_name(k));
        viv_cli_csv_number(fp, res->mean[k], 0);
        viv_cli_csv_number(fp, res->sd[k], 0);
        fprintf(fp, ",%zu", res->points);
        for (int i = 0; i < uq->n; i++)
            viv_cli_csv_number(fp, res->s1[k * uq->n + i], 0);
        for (int i = 0; i < uq->n; i++)
            viv_cli_csv_number(fp, res->st[k * uq->n + i], 0);
        fputc('\n', fp);
    }
}

/* ---------------------------------------------------------------- viv sgc */

static int is_param(const char *name)
{
    for (int i = 0; i < viv_model_param_count(); i++) {
        const char *p;
        viv_model_param_info(i, &p, NULL, NULL, NULL, NULL, NULL);
        if (strcmp(p, name) == 0)
            return 1;
    }
    return 0;
}

/* --uncertain NAME:DELTA (repeatable). */
static int add_uncertain(void *target, const char *cmd, const char *option, const char *value)
{
    viv_uq *uq = target;
    const char *colon = strrchr(value, ':');
    char(*names)[32] = uq->name_buf;
    double delta;
    size_t len = colon ? (size_t)(colon - value) : 0;
    if (!colon || len == 0 || len >= sizeof names[0] || viv_cli_to_double(colon + 1, &delta))
        return viv_cli_usage_error(cmd, "%s '%s': expected NAME:DELTA, e.g. CD0:0.05", option,
                                   value);
    if (uq->n == VIV_SGC_MAX_DIM)
        return viv_cli_usage_error(cmd, "%s: at most %d uncertain parameters", option,
                                   VIV_SGC_MAX_DIM);
    memcpy(names[uq->n], value, len);
    names[uq->n][len] = '\0';
    if (!is_param(names[uq->n]))
        return viv_cli_usage_error(cmd, "%s '%s': unknown parameter (viv params lists them)",
                                   option, names[uq->n]);
    if (!(delta > 0 && delta < 1))
        return viv_cli_usage_error(cmd, "%s '%s': DELTA must lie in (0, 1) (0.05 is +-5 %%)",
                                   option, value);
    for (int i = 0; i < uq->n; i++)
        if (strcmp(uq->names[i], names[uq->n]) == 0)
            return viv_cli_usage_error(cmd, "%s: %s is given twice", option, names[uq->n]);
    uq->names[uq->n] = names[uq->n];
    uq->delta[uq->n++] = delta;
    return 0;
}

/* The grid options after parsing: exactly one way to choose the grid. */
static int check_grid(const char *cmd, viv_uq *uq, int adapt, const char *save, size_t nur,
                      long budget)
{
    if (uq->n == 0)
        return viv_cli_usage_error(cmd, "give at least one --uncertain NAME:DELTA");
    if (uq->level != LEVEL_UNSET && !isnan(uq->tol))
        return viv_cli_usage_error(cmd, "--level and --tol exclude each other");
    if (adapt >= 0 && isnan(uq->tol))
        return viv_cli_usage_error(cmd, "--adapt needs --tol");
    if (!isnan(uq->tol) && !(uq->tol > 0))
        return viv_cli_usage_error(cmd, "--tol %g: must be > 0", uq->tol);
    if (uq->level != LEVEL_UNSET && (uq->level < 0 || uq->level > VIV_SGC_MAX_LEVEL_CC))
        return viv_cli_usage_error(cmd, "--level %ld: must lie in 0 ... %d", uq->level,
                                   VIV_SGC_MAX_LEVEL_CC);
    if (budget < 1)
        return viv_cli_usage_error(cmd, "--budget %ld: must be >= 1", budget);
    if (save && nur != 1)
        return viv_cli_usage_error(cmd, "--save needs exactly one --ur value (got %zu)", nur);
    if (!isnan(uq->tol))
        uq->grid = adapt == 1 ? VIV_UQ_SURPLUS : VIV_UQ_DIMENSION;
    else {
        uq->grid = VIV_UQ_LEVEL;
        uq->level = uq->level == LEVEL_UNSET ? DEFAULT_LEVEL : uq->level;
    }
    return VIV_CLI_OK;
}

static int run_sgc(const char *cmd, viv_cli_model *m, const viv_uq *uq, long budget,
                   const char *save, viv_cli_output *o)
{
    viv_uq_result *res = malloc(m->nur * sizeof *res);
    if (!res)
        return viv_cli_fail(cmd, "out of memory");
    viv_cli_progress bar;
    viv_cli_progress_start(&bar, o, "sgc", m->nur);
    int rc = VIV_CLI_OK;
    for (size_t i = 0; i < m->nur && rc == VIV_CLI_OK; i++) {
        viv_sgc *grid = NULL;
        rc = run_uq(cmd, uq, m->model, m->response, m->ur[i], budget, &res[i],
                    save ? &grid : NULL);
        if (rc == VIV_CLI_OK)
            report_stop(cmd, &res[i]);
        if (rc == VIV_CLI_OK && save && viv_sgc_save(grid, save))
            rc = viv_cli_fail(cmd, "--save: %s", viv_sgc_errmsg(grid));
        viv_sgc_grid_free(grid);
        viv_cli_progress_add(&bar, 1);
    }
    viv_cli_progress_end(&bar);
    if (rc == VIV_CLI_OK && (rc = viv_cli_output_open(cmd, o)) == VIV_CLI_OK) {
        viv_uq_header(o->fp, uq);
        for (size_t i = 0; i < m->nur; i++)
            viv_uq_rows(o->fp, uq, &res[i]);
    }
    free(res);
    return rc;
}

static int sgc(const viv_cli_command *cmd, int argc, char **argv)
{
    viv_cli_model m;
    viv_cli_output o;
    viv_uq uq = {0};
    int adapt = -1;
    long budget = DEFAULT_BUDGET;
    const char *save = NULL;
    uq.level = LEVEL_UNSET;
    uq.tol = NAN;
    const viv_cli_option own[] = {
        {"--uncertain", VIV_CLI_CALL, &uq, "NAME:DELTA",
         "NAME = nominal (1 + DELTA xi), xi uniform on [-1, 1]; repeatable", NULL,
         add_uncertain},
        {"--level", VIV_CLI_LONG, &uq.level, "L",
         "isotropic Clenshaw-Curtis Smolyak level (default 3)", NULL, NULL},
        {"--tol", VIV_CLI_DOUBLE, &uq.tol, "T",
         "adaptive refinement to this tolerance, relative to each measure's magnitude", NULL,
         NULL},
        {"--adapt", VIV_CLI_CHOICE, &adapt, NULL,
         "with --tol: dimension-adaptive (default) or surplus-adaptive local grid",
         adapt_names, NULL},
        {"--budget", VIV_CLI_LONG, &budget, "N",
         "most model runs per U_r of an adaptive run (default 1000)", NULL, NULL},
        {"--save", VIV_CLI_STRING, &save, "FILE",
         "save the surrogate (one --ur only), for viv surrogate eval", NULL, NULL},
        {NULL, 0, NULL, NULL, NULL, NULL, NULL},
    };
    int rc = viv_cli_model_begin(cmd, argc, argv, own, 0, 1, &m, &o);
    if (rc == 0 && (rc = check_grid(cmd->name, &uq, adapt, save, m.nur, budget)) == 0)
        rc = viv_cli_output_close(cmd->name, &o, run_sgc(cmd->name, &m, &uq, budget, save, &o));
    viv_cli_model_free(&m);
    return rc < 0 ? VIV_CLI_OK : rc;
}

const viv_cli_command viv_cmd_sgc = {
    "sgc", "forward UQ: mean, sd and Sobol indices of every measure by sparse-grid collocation",
    "--ur ... --uncertain NAME:DELTA ... [--level L | --tol T [--adapt dimension|surplus]] "
    "[--save FILE] [options]",
    sgc};

/* ---------------------------------------------------------- viv surrogate */

/* One CSV line of `d` numbers into x: 0; -1 if a field is not a number
 * (a header), -2 if the count is wrong. */
static int parse_point(char *line, int d, double *x)
{
    int k = 0;
    double v;
    for (char *tok = strtok(line, ","); tok; tok = strtok(NULL, ",")) {
        while (*tok == ' ' || *tok == '\t')
            tok++;
        size_t len = strlen(tok);
        while (len > 0 && (tok[len - 1] == ' ' || tok[len - 1] == '\t' || tok[len - 1] == '\r'))
            tok[--len] = '\0';
        if (viv_cli_to_double(tok, &v))
            return -1;
        if (k < d)
            x[k] = v;
        k++;
    }
    return k == d ? 0 : -2;
}

/* Every point on stdin (a first line that is not numbers is a header). */
static int read_points(const char *cmd, int d, double **out, size_t *n)
{
    size_t cap = 1024, len = 0;
    double *x = malloc(cap * d * sizeof *x);
    char line[4096];
    long lineno = 0;
    int rc = x ? VIV_CLI_OK : viv_cli_fail(cmd, "out of memory");
    while (rc == VIV_CLI_OK && fgets(line, sizeof line, stdin)) {
        lineno++;
        if (line[strspn(line, " \t\r\n")] == '\0')
            continue;
        line[strcspn(line, "\n")] = '\0';
        if (len == cap) {
            double *p = realloc(x, 2 * cap * d * sizeof *p);
            if (!p) {
                rc = viv_cli_fail(cmd, "out of memory");
                break;
            }
            x = p;
            cap *= 2;
        }
        int got = parse_point(line, d, x + len * d);
        if (got == 0)
            len++;
        else if (got == -2 || lineno > 1 || len > 0)
            rc = viv_cli_fail(cmd, "stdin line %ld: expected %d numbers in [-1, 1]", lineno, d);
    }
    for (size_t k = 0; rc == VIV_CLI_OK && k < len * d; k++)
        if (fabs(x[k]) > 1)
            rc = viv_cli_fail(cmd, "point %zu: coordinate %g is outside [-1, 1]", k / d + 1,
                              x[k]);
    if (rc) {
        free(x);
        return rc;
    }
    *out = x;
    *n = len;
    return VIV_CLI_OK;
}

static int surrogate_eval(const char *cmd, const char *path, viv_cli_output *o)
{
    viv_sgc *s;
    char err[512];
    if (viv_sgc_load(&s, path, err, sizeof err))
        return viv_cli_fail(cmd, "%s", err);
    int d, m;
    double *x = NULL, *y = NULL;
    size_t n = 0;
    viv_sgc_get_size(s, &d, &m);
    int rc = read_points(cmd, d, &x, &n);
    if (rc == VIV_CLI_OK && !(y = malloc((n ? n : 1) * m * sizeof *y)))
        rc = viv_cli_fail(cmd, "out of memory");
    if (rc == VIV_CLI_OK && viv_sgc_eval(s, n, x, y))
        rc = viv_cli_fail(cmd, "%s", viv_sgc_errmsg(s));
    if (rc == VIV_CLI_OK && (rc = viv_cli_output_open(cmd, o)) == VIV_CLI_OK) {
        for (int k = 0; k < m; k++)
            fprintf(o->fp, "%sy%d", k ? "," : "", k + 1);
        fputc('\n', o->fp);
        for (size_t k = 0; k < n; k++)
            viv_cli_csv_row(o->fp, y + k * m, (size_t)m);
    }
    free(x);
    free(y);
    viv_sgc_grid_free(s);
    return rc;
}

static int surrogate(const viv_cli_command *cmd, int argc, char **argv)
{
    viv_cli_output o;
    viv_cli_output_init(&o, NULL);
    const viv_cli_option *const tables[] = {o.options, NULL};
    int npos = 0;
    int rc = viv_cli_parse(cmd, argc, argv, tables, 2, &npos);
    if (rc)
        return rc < 0 ? VIV_CLI_OK : rc;
    if (npos < 1 || strcmp(argv[1], "eval") != 0)
        return viv_cli_usage_error(cmd->name, "expected 'eval FILE' (valid subcommands: eval)");
    if (npos < 2)
        return viv_cli_usage_error(cmd->name, "eval needs the surrogate FILE");
    return viv_cli_output_close(cmd->name, &o, surrogate_eval(cmd->name, argv[2], &o));
}

const viv_cli_command viv_cmd_surrogate = {
    "surrogate",
    "evaluate a surrogate saved by viv sgc --save at points (CSV in [-1, 1]) read from stdin",
    "eval FILE [-o FILE]", surrogate};
