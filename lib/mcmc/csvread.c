/* Numeric CSV data files: a header line naming the columns, then rows of
 * finite numbers.  Anything else is an error that names the line. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mcmc_impl.h"

/* Strip trailing blanks and the line end in place. */
static void chomp(char *s)
{
    size_t n = strlen(s);
    while (n && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ' || s[n - 1] == '\t'))
        s[--n] = '\0';
}

/* Parse exactly ncol comma-separated finite numbers into row. */
static int parse_row(char *err, const char *path, long line, char *s, int ncol, double *row)
{
    char *p = s;
    for (int j = 0; j < ncol; j++) {
        char *end;
        errno = 0;
        double v = strtod(p, &end);
        while (*end == ' ' || *end == '\t')
            end++;
        if (end == p || (*end != ',' && *end != '\0') || (*end == '\0' && j + 1 < ncol))
            return vivp_fail(err, VIV_EFORMAT, "%s:%ld: field %d is not a number, or too few fields",
                            path, line, j + 1);
        /* ERANGE with a finite value is an underflow: a subnormal is the
         * number it is; an overflow is infinite and refused. */
        if (!vivp_finite(v))
            return vivp_fail(err, VIV_EFORMAT, "%s:%ld: field %d is not finite", path, line, j + 1);
        row[j] = v;
        p = end + (*end == ',');
        if (*end == ',' && j + 1 == ncol)
            return vivp_fail(err, VIV_EFORMAT, "%s:%ld: more than %d fields", path, line, ncol);
    }
    return VIV_OK;
}

/* Append a row, growing the array. */
static int push(double **rows, size_t *n, size_t *cap, const double *row, int ncol)
{
    if (*n == *cap) {
        size_t nc = *cap ? 2 * *cap : 256;
        double *r = vivp_realloc(*rows, sizeof *r * nc * ncol);
        if (!r)
            return VIV_ENOMEM;
        *rows = r;
        *cap = nc;
    }
    memcpy(*rows + *n * ncol, row, sizeof *row * ncol);
    (*n)++;
    return VIV_OK;
}

static int read_rows(char *err, const char *path, FILE *f, const char *header, int ncol,
                     double **rows, size_t *nrows)
{
    char buf[4096];
    double row[16];
    size_t cap = 0;
    long line = 0;
    int rc = VIV_OK, have_header = 0, got;
    size_t col = 0;
    while (rc == 0 && (got = vivp_text_line(f, buf, sizeof buf, line == 0, &col))) {
        line++;
        if (got == VIVP_LINE_NUL)
            return vivp_fail(err, VIV_EFORMAT, "%s:%ld:%zu: a NUL byte (not a text file?)", path,
                            line, col);
        if (got == VIVP_LINE_TOO_LONG)
            return vivp_fail(err, VIV_EFORMAT, "%s:%ld: line too long", path, line);
        if (got == VIVP_LINE_ERROR)
            return vivp_fail(err, VIV_EIO, "cannot read %s: %s", path, strerror(errno));
        chomp(buf);
        if (!have_header) {
            if (strcmp(buf, header) != 0)
                return vivp_fail(err, VIV_EFORMAT, "%s:%ld: header must be \"%s\"", path, line,
                                header);
            have_header = 1;
        } else if (*buf) {
            rc = parse_row(err, path, line, buf, ncol, row);
            if (rc == 0 && push(rows, nrows, &cap, row, ncol))
                rc = vivp_fail(err, VIV_ENOMEM, "%s:%ld: out of memory", path, line);
        }
    }
    if (rc == 0 && !have_header)
        rc = vivp_fail(err, VIV_EFORMAT, "%s: empty file (header \"%s\" expected)", path, header);
    if (rc == 0 && *nrows == 0)
        rc = vivp_fail(err, VIV_EFORMAT, "%s: no data rows after the header", path);
    return rc;
}

int vivp_csv_read(char *err, const char *path, const char *header, int ncol, double **rows,
                 size_t *nrows)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return vivp_fail(err, VIV_EIO, "cannot open %s", path);
    if (vivp_text_is_dir(f)) {
        fclose(f);
        return vivp_fail(err, VIV_EIO, "cannot read %s: is a directory", path);
    }
    double *r = NULL;
    size_t n = 0;
    int rc = read_rows(err, path, f, header, ncol, &r, &n);
    fclose(f);
    if (rc != 0) {
        free(r);
        return rc;
    }
    *rows = r;
    *nrows = n;
    return VIV_OK;
}
