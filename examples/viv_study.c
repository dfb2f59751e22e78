/* viv study: run every part of the seed study, time it, write DIR/index.md. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "viv_study.h"

/* The parts, in figure order. */
static const viv_study_part *const parts[] = {
    &viv_study_fig2,
    &viv_study_fig3,
    &viv_study_fig4,
    &viv_study_fig4b,
    &viv_study_fig5,
    &viv_study_fig6,
    &viv_study_da,
};
#define NPARTS (sizeof parts / sizeof parts[0])

#define CMD "study"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* mkdir -p */
static int make_dir(const char *dir)
{
    char path[4096];
    if (snprintf(path, sizeof path, "%s", dir) >= (int)sizeof path)
        return viv_cli_fail(CMD, "--out '%.40s...': path too long", dir);
    for (char *p = path + 1;; p++) {
        int end = *p == '\0';
        if (*p == '/' || end) {
            *p = '\0';
            if (mkdir(path, 0777) != 0 && errno != EEXIST)
                return viv_cli_fail(CMD, "cannot create directory '%s': %s", path,
                                    strerror(errno));
            if (end)
                break;
            *p = '/';
        }
    }
    struct stat sb;
    if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return viv_cli_fail(CMD, "--out '%s' is not a directory", dir);
    return VIV_CLI_OK;
}

/* Is there an executable `name` on PATH? */
static int on_path(const char *name)
{
    const char *path = getenv("PATH");
    char buf[4096];
    for (const char *p = path; p && *p;) {
        size_t len = strcspn(p, ":");
        if (len > 0 && snprintf(buf, sizeof buf, "%.*s/%s", (int)len, p, name) < (int)sizeof buf &&
            access(buf, X_OK) == 0)
            return 1;
        p += len + (p[len] == ':');
    }
    return 0;
}

static int path_of(const viv_study *st, const char *file, const char *ext, char *buf, size_t size)
{
    if (snprintf(buf, size, "%s/%s%s", st->dir, file, ext) >= (int)size)
        return viv_cli_fail(CMD, "path '%s/%s%s' too long", st->dir, file, ext);
    return VIV_CLI_OK;
}

static int open_file(const viv_study *st, const char *file, const char *ext, viv_cli_output *o)
{
    char path[4096];
    int rc = path_of(st, file, ext, path, sizeof path);
    if (rc)
        return rc;
    viv_cli_output_init(o, path);
    return viv_cli_output_open(CMD, o);
}

int viv_study_open(const viv_study *st, const char *file, viv_cli_output *o)
{
    return open_file(st, file, ".csv", o);
}

int viv_study_close(viv_cli_output *o, int status)
{
    return viv_cli_output_close(CMD, o, status);
}

int viv_study_write(const viv_study *st, const viv_study_part *part, const char *header,
                    void (*rows)(FILE *fp, const void *data), const void *data,
                    const char *plot)
{
    viv_cli_output o;
    int rc = viv_study_open(st, part->file, &o);
    if (rc)
        return rc;
    fprintf(o.fp, "%s\n", header);
    rows(o.fp, data);
    rc = viv_study_close(&o, VIV_CLI_OK);
    return rc || !plot ? rc : viv_study_plot(st, part->file, plot);
}

/* `s` as a gnuplot single-quoted string (a quote is doubled). */
static void gnuplot_string(FILE *fp, const char *s)
{
    fputc('\'', fp);
    for (; *s; s++) {
        if (*s == '\'')
            fputc('\'', fp);
        fputc(*s, fp);
    }
    fputc('\'', fp);
}

int viv_study_plot(const viv_study *st, const char *file, const char *script)
{
    if (!st->gnuplot)
        return VIV_CLI_OK;
    char csv[4096], png[4096], tmp[4200];
    int rc = path_of(st, file, ".csv", csv, sizeof csv);
    if (rc || (rc = path_of(st, file, ".png", png, sizeof png)))
        return rc;
    snprintf(tmp, sizeof tmp, "%s.tmp", png);
    FILE *gp = popen("gnuplot", "w");
    if (!gp)
        return viv_cli_fail(CMD, "cannot run gnuplot for %s: %s", png, strerror(errno));
    fputs("set terminal pngcairo size 1200,800 font ',14' linewidth 2\nset output ", gp);
    gnuplot_string(gp, tmp);
    fputs("\ncsv = ", gp);
    gnuplot_string(gp, csv);
    fputs("\nset datafile separator ','\nset key autotitle columnhead\nset grid\n", gp);
    fputs(script, gp);
    fputs("\nunset output\n", gp);
    int status = pclose(gp);
    if (status != 0) {
        unlink(tmp);
        return viv_cli_fail(CMD, "gnuplot failed drawing %s (status %d)", png, status);
    }
    if (rename(tmp, png) != 0)
        return viv_cli_fail(CMD, "cannot rename to '%s': %s", png, strerror(errno));
    return VIV_CLI_OK;
}

int viv_study_model(viv_model **model, viv_response **response)
{
    *model = NULL;
    *response = NULL;
    if (viv_model_new(model) || viv_response_new(response)) {
        viv_model_free(*model);
        *model = NULL;
        return viv_cli_fail(CMD, "out of memory creating the model");
    }
    return VIV_CLI_OK;
}

static int write_index(const viv_study *st, const double *seconds, double total)
{
    viv_cli_output o;
    int rc = open_file(st, "index", ".md", &o);
    if (rc)
        return rc;
    FILE *fp = o.fp;
    fprintf(fp, "# The seed study, reproduced with libviv %s%s\n\n", viv_version_string(),
            st->quick ? " (quick version: coarser grids)" : "");
    fputs("CSV numbers are written with %.17g; a missing value is `nan`.\n\n", fp);
    fputs("| figure | files | what it shows | time [s] |\n|---|---|---|---|\n", fp);
    for (size_t i = 0; i < NPARTS; i++)
        fprintf(fp, "| %s | `%s.csv`%s | %s | %.2f |\n", parts[i]->figure, parts[i]->file,
                st->gnuplot ? ", `.png`" : "", parts[i]->title, seconds[i]);
    fprintf(fp, "\nTotal: %.2f s.%s\n", total,
            st->gnuplot ? "" : " gnuplot is not installed: the plots were skipped.");
    for (size_t i = 0; st->gnuplot && i < NPARTS; i++)
        fprintf(fp, "\n## Figure %s\n\n![Figure %s](%s.png)\n", parts[i]->figure, parts[i]->figure,
                parts[i]->file);
    return viv_cli_output_close(CMD, &o, VIV_CLI_OK);
}

static int study(const viv_cli_command *cmd, int argc, char **argv)
{
    viv_cli_output o;
    viv_study st = {"out/study", 0, 0, &o};
    const viv_cli_option own[] = {
        {"--out", VIV_CLI_STRING, &st.dir, "DIR", "output directory (default out/study)", NULL,
         NULL},
        {"--quick", VIV_CLI_FLAG, &st.quick, NULL, "a reduced version (coarser grids), for tests",
         NULL, NULL},
        {NULL, 0, NULL, NULL, NULL, NULL, NULL},
    };
    viv_cli_output_init(&o, NULL);
    /* The study writes files of its own: --quiet and --progress, no -o. */
    const viv_cli_option *const tables[] = {own, o.options + 1, NULL};
    int rc = viv_cli_parse(cmd, argc, argv, tables, 0, NULL);
    if (rc)
        return rc < 0 ? VIV_CLI_OK : rc;
    if ((rc = make_dir(st.dir)))
        return rc;
    st.gnuplot = on_path("gnuplot");
    double seconds[NPARTS], start = now();
    for (size_t i = 0; i < NPARTS; i++) {
        double t0 = now();
        if ((rc = parts[i]->run(&st, parts[i])))
            return viv_cli_fail(CMD, "figure %s (%s) failed", parts[i]->figure, parts[i]->file);
        seconds[i] = now() - t0;
        printf("figure %-3s %-20s %7.2f s\n", parts[i]->figure, parts[i]->file, seconds[i]);
        fflush(stdout);
    }
    double total = now() - start;
    if ((rc = write_index(&st, seconds, total)))
        return rc;
    printf("total %31.2f s; wrote %s/index.md%s\n", total, st.dir,
           st.gnuplot ? "" : " (gnuplot not found: plots skipped)");
    return VIV_CLI_OK;
}

const viv_cli_command viv_cmd_study = {
    "study", "the seed study: every figure's CSV (and PNG with gnuplot) and DIR/index.md",
    "[--out DIR] [--quick]", study};
