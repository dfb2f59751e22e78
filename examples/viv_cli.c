/* The shared pieces of the viv tool: option parsing, model options, output, progress. */
#include "viv_cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---------------------------------------------------------------- messages */

static void vmessage(const char *cmd, const char *fmt, va_list ap)
{
    fprintf(stderr, "viv%s%s: ", cmd ? " " : "", cmd ? cmd : "");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
}

int viv_cli_usage_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmessage(cmd, fmt, ap);
    va_end(ap);
    fprintf(stderr, "Try 'viv %s%s--help'.\n", cmd ? cmd : "", cmd ? " " : "");
    return VIV_CLI_USAGE;
}

int viv_cli_fail(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmessage(cmd, fmt, ap);
    va_end(ap);
    return VIV_CLI_FAIL;
}

int viv_cli_to_double(const char *s, double *v)
{
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(x))
        return -1;
    *v = x;
    return 0;
}

static int to_long(const char *s, long *v)
{
    char *end;
    errno = 0;
    long x = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE)
        return -1;
    *v = x;
    return 0;
}

/* ------------------------------------------------------------------- parse */

static const char *kind_metavar(const viv_cli_option *o)
{
    return o->metavar ? o->metavar : "VALUE";
}

/* "a|b|c" into buf. */
static const char *choice_list(const char *const *choices, char *buf, size_t size)
{
    buf[0] = '\0';
    for (size_t i = 0; choices[i]; i++) {
        size_t len = strlen(buf);
        snprintf(buf + len, size - len, "%s%s", i ? "|" : "", choices[i]);
    }
    return buf;
}

static void print_help(const viv_cli_command *cmd, const viv_cli_option *const *tables)
{
    printf("usage: viv %s %s\n\n%s\n\noptions:\n", cmd->name, cmd->usage, cmd->summary);
    for (size_t t = 0; tables[t]; t++)
        for (const viv_cli_option *o = tables[t]; o->name; o++) {
            char arg[160] = "";
            if (o->kind == VIV_CLI_CHOICE) {
                char list[128];
                snprintf(arg, sizeof arg, " %s", choice_list(o->choices, list, sizeof list));
            } else if (o->kind != VIV_CLI_FLAG)
                snprintf(arg, sizeof arg, " %s", kind_metavar(o));
            char head[200];
            snprintf(head, sizeof head, "%s%s", o->name, arg);
            if (strlen(head) > 28) /* a long choice list: help on the next line */
                printf("  %s\n  %-28s %s\n", head, "", o->help);
            else
                printf("  %-28s %s\n", head, o->help);
        }
    printf("  %-28s %s\n", "--help", "show this help");
}

static const viv_cli_option *find_option(const viv_cli_option *const *tables, const char *name,
                                         size_t len)
{
    for (size_t t = 0; tables[t]; t++)
        for (const viv_cli_option *o = tables[t]; o->name; o++)
            if (strlen(o->name) == len && strncmp(o->name, name, len) == 0)
                return o;
    return NULL;
}

static int unknown_option(const char *cmd, const char *arg, const viv_cli_option *const *tables)
{
    char list[1024] = "";
    for (size_t t = 0; tables[t]; t++)
        for (const viv_cli_option *o = tables[t]; o->name; o++) {
            size_t len = strlen(list);
            snprintf(list + len, sizeof list - len, "%s%s", len ? ", " : "", o->name);
        }
    return viv_cli_usage_error(cmd, "unknown option '%s' (valid: %s, --help)", arg, list);
}

/* Store `value` for option `o`. */
static int store(const char *cmd, const viv_cli_option *o, const char *value)
{
    switch (o->kind) {
    case VIV_CLI_DOUBLE:
        if (viv_cli_to_double(value, o->target))
            return viv_cli_usage_error(cmd, "%s '%s' is not a finite number", o->name, value);
        return 0;
    case VIV_CLI_LONG:
        if (to_long(value, o->target))
            return viv_cli_usage_error(cmd, "%s '%s' is not an integer", o->name, value);
        return 0;
    case VIV_CLI_STRING:
        *(const char **)o->target = value;
        return 0;
    case VIV_CLI_CHOICE:
        for (int i = 0; o->choices[i]; i++)
            if (strcmp(o->choices[i], value) == 0) {
                *(int *)o->target = i;
                return 0;
            }
        {
            char list[128];
            return viv_cli_usage_error(cmd, "%s '%s' is not one of %s", o->name, value,
                                       choice_list(o->choices, list, sizeof list));
        }
    case VIV_CLI_CALL:
        return o->call(o->target, cmd, o->name, value);
    default:
        return viv_cli_usage_error(cmd, "%s takes no value", o->name);
    }
}

int viv_cli_parse(const viv_cli_command *cmd, int argc, char **argv,
                  const viv_cli_option *const *tables, int max_pos, int *npos)
{
    int pos = 0, only_pos = 0;
    for (int i = 1; i < argc; i++) {
        char *arg = argv[i];
        if (only_pos || arg[0] != '-' || arg[1] == '\0') {
            if (pos >= max_pos)
                return viv_cli_usage_error(cmd->name, "unexpected argument '%s'", arg);
            argv[++pos] = arg;
            continue;
        }
        if (strcmp(arg, "--") == 0) {
            only_pos = 1;
            continue;
        }
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            print_help(cmd, tables);
            return -1;
        }
        const char *eq = strchr(arg, '=');
        size_t len = eq && arg[1] == '-' ? (size_t)(eq - arg) : strlen(arg);
        const viv_cli_option *o = find_option(tables, arg, len);
        if (!o)
            return unknown_option(cmd->name, arg, tables);
        if (o->kind == VIV_CLI_FLAG) {
            if (len != strlen(arg))
                return viv_cli_usage_error(cmd->name, "%s takes no value", o->name);
            *(int *)o->target = 1;
            continue;
        }
        const char *value = len != strlen(arg) ? arg + len + 1 : NULL;
        if (!value && i + 1 < argc)
            value = argv[++i];
        if (!value) {
            char list[128];
            return viv_cli_usage_error(cmd->name, "%s needs a value (%s)", o->name,
                                       o->kind == VIV_CLI_CHOICE
                                           ? choice_list(o->choices, list, sizeof list)
                                           : kind_metavar(o));
        }
        int rc = store(cmd->name, o, value);
        if (rc)
            return rc;
    }
    if (npos)
        *npos = pos;
    return 0;
}

/* ---------------------------------------------------------- model options */

static const char *const coupling_names[] = {"acceleration", "velocity", "displacement", NULL};

/* Grow `*buf` (of `*cap` elements of `size`) to hold `need`. */
static int reserve(void *buf, size_t *cap, size_t need, size_t size)
{
    if (need <= *cap)
        return 0;
    size_t cap2 = *cap ? *cap : 8;
    while (cap2 < need)
        cap2 *= 2;
    void *p = realloc(*(void **)buf, cap2 * size);
    if (!p)
        return -1;
    *(void **)buf = p;
    *cap = cap2;
    return 0;
}

/* A U_r list may not be absurdly long (it is held in memory and run). */
#define UR_MAX 1000000

/* Split "A:B:C" (or "A") into numbers; returns how many, or -1 when malformed. */
static int split_numbers(const char *value, double *a, int max)
{
    char buf[256];
    int n = 0;
    if (strlen(value) >= sizeof buf)
        return -1;
    strcpy(buf, value);
    for (char *tok = buf, *colon; n < max; tok = colon + 1) {
        colon = strchr(tok, ':');
        if (colon)
            *colon = '\0';
        if (viv_cli_to_double(tok, &a[n++]))
            return -1;
        if (!colon)
            return n;
    }
    return -1;
}

/* --ur START:STOP:STEP or --ur VALUE, appended in order. */
static int parse_ur(void *target, const char *cmd, const char *option, const char *value)
{
    viv_cli_model *m = target;
    double a[3];
    int n = split_numbers(value, a, 3);
    if (n != 1 && n != 3)
        return viv_cli_usage_error(cmd, "%s '%s' is not START:STOP:STEP or VALUE", option, value);
    if (a[0] < 0)
        return viv_cli_usage_error(cmd, "%s '%s': reduced velocity must be >= 0", option, value);
    size_t count = 1;
    if (n == 3) {
        if (a[2] <= 0)
            return viv_cli_usage_error(cmd, "%s '%s': STEP must be > 0", option, value);
        if (a[1] < a[0])
            return viv_cli_usage_error(cmd, "%s '%s': STOP must be >= START", option, value);
        double k = floor((a[1] - a[0]) / a[2] + 1e-9);
        if (k >= UR_MAX)
            return viv_cli_usage_error(cmd, "%s '%s' gives more than %d values", option, value,
                                       UR_MAX);
        count = (size_t)k + 1;
    }
    if (m->nur + count > UR_MAX)
        return viv_cli_usage_error(cmd, "%s: more than %d values in all", option, UR_MAX);
    if (reserve(&m->ur, &m->ur_cap, m->nur + count, sizeof *m->ur))
        return viv_cli_fail(cmd, "%s: out of memory", option);
    for (size_t i = 0; i < count; i++)
        m->ur[m->nur++] = n == 3 ? a[0] + (double)i * a[2] : a[0];
    return 0;
}

/* The parameter names, comma separated, for messages. */
static const char *param_names(char *buf, size_t size)
{
    buf[0] = '\0';
    for (int i = 0; i < viv_model_param_count(); i++) {
        const char *name;
        viv_model_param_info(i, &name, NULL, NULL, NULL, NULL, NULL);
        size_t len = strlen(buf);
        snprintf(buf + len, size - len, "%s%s", i ? ", " : "", name);
    }
    return buf;
}

static int param_known(const char *name, size_t len)
{
    for (int i = 0; i < viv_model_param_count(); i++) {
        const char *p;
        viv_model_param_info(i, &p, NULL, NULL, NULL, NULL, NULL);
        if (strlen(p) == len && strncmp(p, name, len) == 0)
            return 1;
    }
    return 0;
}

/* --set NAME=VALUE: the name must be a model parameter, the value a number. */
static int parse_set(void *target, const char *cmd, const char *option, const char *value)
{
    viv_cli_model *m = target;
    const char *eq = strchr(value, '=');
    double v;
    char names[512];
    if (!eq)
        return viv_cli_usage_error(cmd, "%s '%s' is not NAME=VALUE", option, value);
    if (!param_known(value, (size_t)(eq - value)))
        return viv_cli_usage_error(cmd, "%s '%s': unknown parameter '%.*s' (valid: %s)", option,
                                   value, (int)(eq - value), value,
                                   param_names(names, sizeof names));
    if (viv_cli_to_double(eq + 1, &v))
        return viv_cli_usage_error(cmd, "%s '%s': '%s' is not a finite number", option, value,
                                   eq + 1);
    if (reserve(&m->sets, &m->sets_cap, m->nsets + 1, sizeof *m->sets))
        return viv_cli_fail(cmd, "%s: out of memory", option);
    m->sets[m->nsets++] = value;
    return 0;
}

void viv_cli_model_init(viv_cli_model *m)
{
    memset(m, 0, sizeof *m);
    m->coupling = -1;
    m->rtol = 1e-8;
    m->atol = 1e-10;
    m->t_end = 200;
    m->window = 50;
    const viv_cli_option table[9] = {
        {"--ur", VIV_CLI_CALL, m, "START:STOP:STEP|VALUE",
         "reduced velocities (repeatable, kept in order)", NULL, parse_ur},
        {"--params", VIV_CLI_STRING, &m->params, "FILE", "model parameters from a file", NULL,
         NULL},
        {"--set", VIV_CLI_CALL, m, "NAME=VALUE",
         "a model parameter (repeatable, overrides --params)",
         NULL, parse_set},
        {"--coupling", VIV_CLI_CHOICE, &m->coupling, NULL, "wake coupling (default acceleration)",
         coupling_names, NULL},
        {"--rtol", VIV_CLI_DOUBLE, &m->rtol, "R", "relative tolerance (default 1e-8)", NULL, NULL},
        {"--atol", VIV_CLI_DOUBLE, &m->atol, "A", "absolute tolerance (default 1e-10)", NULL, NULL},
        {"--t-end", VIV_CLI_DOUBLE, &m->t_end, "S", "simulated time [s] (default 200)", NULL, NULL},
        {"--window", VIV_CLI_DOUBLE, &m->window, "S", "measuring window [s] (default 50)", NULL,
         NULL},
        {NULL, 0, NULL, NULL, NULL, NULL, NULL},
    };
    memcpy(m->options, table, sizeof table);
}

void viv_cli_model_free(viv_cli_model *m)
{
    if (!m)
        return;
    free(m->ur);
    free(m->sets);
    viv_model_free(m->model);
    viv_response_free(m->response);
    m->ur = NULL;
    m->sets = NULL;
    m->model = NULL;
    m->response = NULL;
    m->nur = m->ur_cap = m->nsets = m->sets_cap = 0;
}

/* Apply every --set in order (names were checked while parsing). */
static int apply_sets(const char *cmd, viv_cli_model *m)
{
    for (size_t i = 0; i < m->nsets; i++) {
        const char *eq = strchr(m->sets[i], '=');
        char name[64];
        double v;
        snprintf(name, sizeof name, "%.*s", (int)(eq - m->sets[i]), m->sets[i]);
        viv_cli_to_double(eq + 1, &v);
        if (viv_model_set(m->model, name, v))
            return viv_cli_usage_error(cmd, "--set '%s': %s", m->sets[i],
                                       viv_model_errmsg(m->model));
    }
    return VIV_CLI_OK;
}

int viv_cli_model_setup(const char *cmd, viv_cli_model *m)
{
    if (viv_model_new(&m->model) || viv_response_new(&m->response))
        return viv_cli_fail(cmd, "out of memory creating the model");
    int coupling;
    if (m->params && viv_model_read_params(m->model, m->params))
        return viv_cli_fail(cmd, "--params '%s': %s", m->params, viv_model_errmsg(m->model));
    int rc = apply_sets(cmd, m);
    if (rc)
        return rc;
    if (m->coupling >= 0 && (viv_coupling_from_name(coupling_names[m->coupling], &coupling) ||
                             viv_model_set_coupling(m->model, coupling)))
        return viv_cli_fail(cmd, "--coupling: %s", viv_model_errmsg(m->model));
    if (viv_response_set_tolerances(m->response, m->rtol, m->atol))
        return viv_cli_usage_error(cmd, "--rtol %g --atol %g: %s", m->rtol, m->atol,
                                   viv_response_errmsg(m->response));
    if (viv_response_set_times(m->response, m->t_end, m->window))
        return viv_cli_usage_error(cmd, "--t-end %g --window %g: %s", m->t_end, m->window,
                                   viv_response_errmsg(m->response));
    return VIV_CLI_OK;
}

int viv_cli_model_need_ur(const char *cmd, const viv_cli_model *m, size_t want)
{
    if (want == 0 && m->nur == 0)
        return viv_cli_usage_error(cmd, "--ur is required (START:STOP:STEP or VALUE)");
    if (want > 0 && m->nur != want)
        return viv_cli_usage_error(cmd, "--ur takes exactly %zu value%s here (got %zu)", want,
                                   want == 1 ? "" : "s", m->nur);
    return VIV_CLI_OK;
}

int viv_cli_model_begin(const viv_cli_command *cmd, int argc, char **argv,
                        const viv_cli_option *own, size_t nur, int uses_window,
                        viv_cli_model *m, viv_cli_output *o)
{
    static const viv_cli_option none[] = {{NULL, 0, NULL, NULL, NULL, NULL, NULL}};
    viv_cli_model_init(m);
    viv_cli_output_init(o, NULL);
    const viv_cli_option *const tables[] = {m->options, own ? own : none, o->options, NULL};
    int rc = viv_cli_parse(cmd, argc, argv, tables, 0, NULL);
    if (rc == 0)
        rc = viv_cli_model_need_ur(cmd->name, m, nur);
    if (rc == 0 && !uses_window && m->window > m->t_end)
        m->window = m->t_end;
    return rc ? rc : viv_cli_model_setup(cmd->name, m);
}

/* ----------------------------------------------------------------- output */

void viv_cli_output_init(viv_cli_output *o, const char *path)
{
    memset(o, 0, sizeof *o);
    o->path = path;
    const viv_cli_option table[4] = {
        {"-o", VIV_CLI_STRING, &o->path, "FILE", "write to FILE instead of standard output", NULL,
         NULL},
        {"--quiet", VIV_CLI_FLAG, &o->quiet, NULL, "no progress bar", NULL, NULL},
        {"--progress", VIV_CLI_FLAG, &o->progress, NULL,
         "progress bar on standard error even when it is not a terminal", NULL, NULL},
        {NULL, 0, NULL, NULL, NULL, NULL, NULL},
    };
    memcpy(o->options, table, sizeof table);
}

/* Forget the temporary file (and remove it when `remove_it`). */
static void drop_tmp(viv_cli_output *o, int remove_it)
{
    if (remove_it)
        unlink(o->tmp);
    free(o->tmp);
    free(o->dest);
    o->tmp = o->dest = NULL;
}

int viv_cli_output_open(const char *cmd, viv_cli_output *o)
{
    if (!o->path) {
        o->fp = stdout;
        return VIV_CLI_OK;
    }
    size_t len = strlen(o->path);
    o->dest = malloc(len + 1);
    o->tmp = malloc(len + 8);
    if (!o->tmp || !o->dest) {
        drop_tmp(o, 0);
        return viv_cli_fail(cmd, "out of memory");
    }
    memcpy(o->dest, o->path, len + 1);
    memcpy(o->tmp, o->path, len);
    memcpy(o->tmp + len, ".XXXXXX", 8);
    int fd = mkstemp(o->tmp);
    if (fd < 0) {
        int e = errno;
        drop_tmp(o, 0);
        return viv_cli_fail(cmd, "cannot create '%s': %s", o->path, strerror(e));
    }
    /* mkstemp makes the file private; give it the usual permissions. */
    mode_t mask = umask(0);
    umask(mask);
    if (fchmod(fd, 0666 & ~mask) != 0 || !(o->fp = fdopen(fd, "w"))) {
        int e = errno;
        close(fd);
        drop_tmp(o, 1);
        return viv_cli_fail(cmd, "cannot write '%s': %s", o->path, strerror(e));
    }
    return VIV_CLI_OK;
}

int viv_cli_output_close(const char *cmd, viv_cli_output *o, int status)
{
    if (!o->fp)
        return status;
    if (o->fp == stdout) {
        o->fp = NULL;
        if (fflush(stdout) != 0 && status == VIV_CLI_OK)
            return viv_cli_fail(cmd, "writing standard output: %s", strerror(errno));
        return status;
    }
    int bad = ferror(o->fp);
    bad |= fclose(o->fp) != 0;
    o->fp = NULL;
    if (status == VIV_CLI_OK && bad)
        status = viv_cli_fail(cmd, "writing '%s' failed", o->dest);
    if (status == VIV_CLI_OK && rename(o->tmp, o->dest) != 0)
        status = viv_cli_fail(cmd, "cannot rename to '%s': %s", o->dest, strerror(errno));
    drop_tmp(o, status != VIV_CLI_OK);
    return status;
}

void viv_cli_csv_number(FILE *fp, double v, int first)
{
    if (!first)
        fputc(',', fp);
    if (isnan(v))
        fputs("nan", fp);
    else
        fprintf(fp, "%.17g", v);
}

void viv_cli_csv_row(FILE *fp, const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        viv_cli_csv_number(fp, v[i], i == 0);
    fputc('\n', fp);
}

/* --------------------------------------------------------------- progress */

#define BAR_WIDTH 40

static void progress_draw(const viv_cli_progress *p)
{
    int fill = p->total ? (int)(BAR_WIDTH * p->done / p->total) : BAR_WIDTH;
    fprintf(stderr, "\r%s [%.*s%*s] %zu/%zu", p->label, fill,
            "########################################", BAR_WIDTH - fill, "", p->done, p->total);
    fflush(stderr);
}

void viv_cli_progress_start(viv_cli_progress *p, const viv_cli_output *o, const char *label,
                            size_t total)
{
    p->on = !o->quiet && (o->progress || isatty(STDERR_FILENO));
    p->total = total;
    p->done = 0;
    p->label = label;
    if (p->on)
        progress_draw(p);
}

void viv_cli_progress_add(viv_cli_progress *p, size_t done)
{
    p->done += done;
    if (p->done > p->total)
        p->done = p->total;
    if (p->on)
        progress_draw(p);
}

void viv_cli_progress_end(viv_cli_progress *p)
{
    if (p->on)
        fputc('\n', stderr);
    p->on = 0;
}

/* ------------------------------------------------------------------ sweep */

/* Enough chunks for a bar that moves, few enough to keep the threads busy. */
#define SWEEP_CHUNKS 40

int viv_cli_sweep(const char *cmd, viv_response *r, const viv_model *model, const double *ur,
                  size_t n, double *out, viv_cli_progress *bar)
{
    size_t chunk = n / SWEEP_CHUNKS + 1;
    for (size_t i = 0; i < n; i += chunk) {
        size_t k = n - i < chunk ? n - i : chunk;
        if (viv_response_sweep(r, model, ur + i, k, out + i * VIV_NMEASURES))
            return viv_cli_fail(cmd, "sweep failed: %s", viv_response_errmsg(r));
        viv_cli_progress_add(bar, k);
    }
    return VIV_CLI_OK;
}
