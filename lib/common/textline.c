/* One line of a text file for the readers (internal.h): the line end, a
 * byte-order mark and NUL bytes handled once for every format. */
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "internal.h"

/* The UTF-8 byte-order mark that spreadsheet programs put at the start of
 * the files they save: invisible in a message, so it is skipped. */
static const char BOM[] = "\xEF\xBB\xBF";

int vivp_text_line(FILE *f, char *buf, size_t size, int first, size_t *col)
{
    size_t n = 0;
    int c;
    while ((c = getc(f)) != EOF && c != '\n') {
        if (c == '\0') {
            *col = n + 1;
            return VIVP_LINE_NUL;
        }
        if (n + 1 >= size)
            return VIVP_LINE_TOO_LONG;
        buf[n++] = (char)c;
        if (first && n == 3 && memcmp(buf, BOM, 3) == 0)
            n = 0;
    }
    buf[n] = '\0';
    if (ferror(f))
        return VIVP_LINE_ERROR;
    return c == EOF && n == 0 ? 0 : 1;
}

int vivp_text_is_dir(FILE *f)
{
    struct stat st;
    return fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode);
}
