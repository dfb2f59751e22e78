/* The viv tool's messages and its table-driven option parser (cli.h). */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- messages */

/* Only the root rank speaks (viv-mpi: rank 0; every rank has the same to say). */
static void vmessage(const char *cmd, const char *fmt, va_list ap)
{
    if (!viv_cli_is_root())
        return;
    fprintf(stderr, "viv%s%s: ", cmd ? " " : "", cmd ? cmd : "");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
}

static void try_help(const char *cmd)
{
    if (viv_cli_is_root())
        fprintf(stderr, "Try 'viv %s%s--help'.\n", cmd ? cmd : "", cmd ? " " : "");
}

void viv_cli_note(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmessage(cmd, fmt, ap);
    va_end(ap);
}

void viv_cli_printf(const char *fmt, ...)
{
    if (!viv_cli_is_root())
        return;
    va_list ap;
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
}

int viv_cli_usage_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmessage(cmd, fmt, ap);
    va_end(ap);
    try_help(cmd);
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

int viv_cli_refused(const char *cmd, int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmessage(cmd, fmt, ap);
    va_end(ap);
    if (viv_cli_exit_status(status) == VIV_CLI_FAIL)
        return VIV_CLI_FAIL;
    try_help(cmd);
    return VIV_CLI_USAGE;
}

int viv_cli_exit_status(int status)
{
    if (status == VIV_OK)
        return VIV_CLI_OK;
    return status == VIV_EINVAL || status == VIV_EBUDGET ? VIV_CLI_USAGE : VIV_CLI_FAIL;
}

int viv_cli_to_double(const char *s, double *v)
{
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    /* ERANGE with a finite result is an underflow: a subnormal such as
     * 1e-320 is the number it is (overflow gives an infinity, refused). */
    if (end == s || *end != '\0' || !isfinite(x))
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
    if (!viv_cli_is_root())
        return;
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

