/* Parameter files: `NAME = VALUE` lines, `#` comments. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model_impl.h"

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    char *e = s + strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\n' || e[-1] == '\r'))
        *--e = '\0';
    return s;
}

/* One line into (name, value); 0 for a blank or comment line, 1 for an
 * assignment, VIV_EFORMAT with a message otherwise. */
static int parse_line(char *line, const char **name, double *value, char *why)
{
    char *hash = strchr(line, '#');
    if (hash)
        *hash = '\0';
    char *s = trim(line);
    if (*s == '\0')
        return 0;
    char *eq = strchr(s, '=');
    if (!eq)
        return vivp_fail(why, VIV_EFORMAT, "expected NAME = VALUE");
    *eq = '\0';
    char *n = trim(s), *v = trim(eq + 1), *end;
    if (*n == '\0')
        return vivp_fail(why, VIV_EFORMAT, "missing parameter name");
    errno = 0;
    *value = strtod(v, &end);
    /* ERANGE with a finite value is an underflow: a subnormal is the number
     * it is.  An overflow is refused here, a written "nan" or "inf" by the
     * parameter's range. */
    if (*v == '\0' || *end != '\0' || (errno == ERANGE && !vivp_finite(*value)))
        return vivp_fail(why, VIV_EFORMAT, "value '%s' of %s is not a number", v, n);
    *name = n;
    return 1;
}

int viv_model_read_params(viv_model *model, const char *path)
{
    if (!model)
        return vivp_fail_null(NULL, __func__, "model");
    if (!path)
        return vivp_fail(model->err, VIV_EINVAL, "parameter file path is NULL");
    FILE *f = fopen(path, "r");
    if (!f)
        return vivp_fail(model->err, VIV_EIO, "cannot open parameter file %s: %s", path,
                        strerror(errno));
    if (vivp_text_is_dir(f)) {
        fclose(f);
        return vivp_fail(model->err, VIV_EIO, "cannot read parameter file %s: is a directory",
                        path);
    }
    double p[P_COUNT];
    int seen[P_COUNT] = {0};
    memcpy(p, model->p, sizeof p);
    char line[1024], why[VIV_ERRMSG_SIZE];
    int lineno = 0, rc = VIV_OK, got;
    size_t col = 0;
    while (rc == VIV_OK && (got = vivp_text_line(f, line, sizeof line, lineno == 0, &col))) {
        lineno++;
        const char *name = NULL;
        double value = 0;
        int i, kind;
        if (got == VIVP_LINE_NUL)
            rc = vivp_fail(why, VIV_EFORMAT, "a NUL byte (not a text file?)");
        else if (got == VIVP_LINE_TOO_LONG)
            rc = vivp_fail(why, VIV_EFORMAT, "line too long");
        else if (got == VIVP_LINE_ERROR)
            rc = vivp_fail(why, VIV_EIO, "read error: %s", strerror(errno));
        else if ((kind = parse_line(line, &name, &value, why)) < 0)
            rc = kind;
        else if (kind == 0)
            continue;
        else if (vivp_model_check_param(name, value, &i, why))
            rc = VIV_EFORMAT;
        else if (seen[i]++)
            rc = vivp_fail(why, VIV_EFORMAT, "parameter %s given twice", name);
        else
            p[i] = value;
    }
    fclose(f);
    if (rc && got == VIVP_LINE_NUL) /* the line and column of the NUL */
        return vivp_fail(model->err, rc, "%s:%d:%zu: %s", path, lineno, col, why);
    if (rc)
        return vivp_fail(model->err, rc, "%s:%d: %s", path, lineno, why);
    memcpy(model->p, p, sizeof p);
    return VIV_OK;
}

static int params_writer(FILE *f, const void *ctx)
{
    const viv_model *model = ctx;
    fprintf(f, "# libviv %s model parameters\n", viv_version_string());
    for (int i = 0; i < P_COUNT; i++) {
        const char *name, *unit;
        viv_model_param_info(i, &name, &unit, NULL, NULL, NULL, NULL);
        fprintf(f, "%-5s = %.17g  # %s\n", name, model->p[i], unit);
    }
    return 0;
}

int viv_model_write_params(const viv_model *model, const char *path)
{
    if (!model)
        return vivp_fail_null(NULL, __func__, "model");
    /* A const handle: the message goes to viv_last_errmsg() only. */
    if (!path)
        return vivp_fail(NULL, VIV_EINVAL, "parameter file path is NULL");
    return vivp_write_file(NULL, path, params_writer, model);
}
