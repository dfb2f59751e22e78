/*
 * The pieces every `viv` command shares: the command table entry, a
 * table-driven option parser (which also writes `viv CMD --help`), the
 * model options of docs/cli.md, CSV output to stdout or `-o FILE` (temporary
 * name + rename), a progress bar, and the exit codes.
 *
 * Adding a command: write `examples/viv/<name>.c` defining
 *     const viv_cli_command viv_cmd_<name> = {"name", "one line", "usage", run};
 * declare it below and add it to the table in main.c.  Inside `run`, list
 * the command's own options in a viv_cli_option table and hand it to
 * viv_cli_model_begin() (a command that runs the model) or to
 * viv_cli_parse() with the other tables it takes (`m.options`,
 * `o.options`); return a VIV_CLI_* code.  `viv CMD --help` is written
 * from the tables.
 */
#ifndef VIV_CLI_H
#define VIV_CLI_H

#include <stddef.h>
#include <stdio.h>

#include <viv.h>

/* The library's atomic file replacement, compiled into the tool from the
 * same source (lib/common/atomic_write.c): the tool cannot call the
 * library's hidden symbols. */
#include "../../lib/common/atomic_write.h"

/* The layer over MPI of viv-mpi (the serial calls in viv): dist.h. */
#include "dist.h"

/** Exit codes (docs/cli.md). */
enum { VIV_CLI_OK = 0, VIV_CLI_FAIL = 1, VIV_CLI_USAGE = 2 };

/** One command of the tool. */
typedef struct viv_cli_command {
    const char *name;    /**< as typed: "sweep" */
    const char *summary; /**< one line for `viv help` */
    const char *usage;   /**< the synopsis after "viv NAME ", e.g. "--ur ... [options]" */
    /** Runs the command; `argv[0]` is its name.  Returns a VIV_CLI_* code. */
    int (*run)(const struct viv_cli_command *cmd, int argc, char **argv);
} viv_cli_command;

/* The commands (one file each); main.c lists them in its table. */
extern const viv_cli_command viv_cmd_sweep;    /* sweep.c */
extern const viv_cli_command viv_cmd_simulate; /* simulate.c */
extern const viv_cli_command viv_cmd_params;   /* params.c */
extern const viv_cli_command viv_cmd_synth;    /* synth.c */
extern const viv_cli_command viv_cmd_calibrate; /* calibrate.c */
extern const viv_cli_command viv_cmd_study;    /* study/study.c */
extern const viv_cli_command viv_cmd_sgc;       /* sgc.c */
extern const viv_cli_command viv_cmd_surrogate; /* surrogate.c */

/* ---------------------------------------------------------------- options */

/** How an option's value is stored. */
enum viv_cli_kind {
    VIV_CLI_FLAG,   /**< no value; `*(int *)target = 1` */
    VIV_CLI_DOUBLE, /**< a finite number into `*(double *)target` */
    VIV_CLI_LONG,   /**< an integer into `*(long *)target` */
    VIV_CLI_STRING, /**< `*(const char **)target = value` */
    VIV_CLI_CHOICE, /**< one of `choices` (NULL-terminated); its index into `*(int *)target` */
    VIV_CLI_CALL    /**< `call(target, value)` decides (repeatable options, ranges, ...) */
};

/**
 * A value handler for VIV_CLI_CALL (`cmd` is the command's name, for
 * messages).  Returns 0, or VIV_CLI_USAGE / VIV_CLI_FAIL after printing
 * (with viv_cli_usage_error() / viv_cli_fail()) what is wrong.
 */
typedef int (*viv_cli_call_fn)(void *target, const char *cmd, const char *option,
                               const char *value);

/** One option; tables end with an entry whose `name` is NULL. */
typedef struct viv_cli_option {
    const char *name;    /**< "--dt-out" */
    int kind;            /**< a viv_cli_kind */
    void *target;        /**< where the value goes (see viv_cli_kind) */
    const char *metavar; /**< the value's name in help ("S"); unused for flags */
    const char *help;    /**< one line */
    const char *const *choices; /**< VIV_CLI_CHOICE only */
    viv_cli_call_fn call;       /**< VIV_CLI_CALL only */
} viv_cli_option;

/**
 * Parse `argv[1..argc-1]` of command `cmd` against the NULL-terminated
 * list of option tables.  `--help` prints the command's help and returns
 * -1 (the caller exits 0).  Arguments that are not options are moved, in
 * order, to `argv[1..*npos]`; more than `max_pos` of them is a usage error.
 * `npos` may be NULL when `max_pos` is 0.
 * @return 0, -1 after --help, or VIV_CLI_USAGE (message printed).
 */
int viv_cli_parse(const viv_cli_command *cmd, int argc, char **argv,
                  const viv_cli_option *const *tables, int max_pos, int *npos);

/** Print `viv CMD: <formatted message>` and a pointer to --help; returns VIV_CLI_USAGE. */
int viv_cli_usage_error(const char *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/**
 * The exit status of a library call's status when it set up what the user asked for: a
 * refused value (VIV_EINVAL) or a request over a limit the user can raise (VIV_EBUDGET: a
 * run no step budget reaches, more memory than allowed) is a usage error, 2; anything else
 * (VIV_ENOMEM above all: out of memory is never the user's mistake) a failure, 1; 0 is 0.
 */
int viv_cli_exit_status(int status);

/**
 * Print `viv CMD: <formatted message>` for a library call that returned `status`, with the
 * pointer to --help when that is a usage error; returns viv_cli_exit_status(status).
 */
int viv_cli_refused(const char *cmd, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/** Print `viv CMD: <formatted message>` to stderr; returns VIV_CLI_FAIL. */
int viv_cli_fail(const char *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/** Print `viv CMD: <formatted message>` to stderr (a warning or a note, no status). */
void viv_cli_note(const char *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/** printf() to standard output (the tool's reports besides CSV: `viv study`'s lines). */
void viv_cli_printf(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* Every message, help text and report above is printed by the root rank only
 * (viv_cli_is_root(): always in viv, rank 0 in viv-mpi). */

/** Parse a whole string as a finite double; 0 or -1. */
int viv_cli_to_double(const char *s, double *v);

/* ---------------------------------------------------------- model options */

/** Number of wake couplings (`enum viv_coupling`). */
#define VIV_CLI_NCOUPLINGS (VIV_COUPLING_DISPLACEMENT + 1)

/**
 * The model options of docs/cli.md, as parsed (apply them with
 * viv_cli_model_setup).  Its option table points into it: do not copy one.
 */
typedef struct viv_cli_model {
    double *ur;             /**< --ur values in the order given */
    size_t nur, ur_cap;
    const char *params;     /**< --params FILE or NULL */
    const char **sets;      /**< --set NAME=VALUE strings, in order */
    size_t nsets, sets_cap;
    int coupling;           /**< a viv_coupling value, -1 = not given */
    /** The --coupling choices: viv_coupling_name() of each, NULL-terminated. */
    const char *couplings[VIV_CLI_NCOUPLINGS + 1];
    double rtol, atol;      /**< defaults VIV_RESPONSE_{RTOL,ATOL}_DEFAULT */
    double t_end, window;   /**< defaults VIV_RESPONSE_{T_END,WINDOW}_DEFAULT */
    /* Built by viv_cli_model_setup(): */
    viv_model *model;
    viv_response *response;
    /** --ur, --params, --set, --coupling, --rtol, --atol, --t-end, --window. */
    viv_cli_option options[9];
} viv_cli_model;

/** Fill `m` with the defaults and its option table `m->options`. */
void viv_cli_model_init(viv_cli_model *m);
/** Free what `m` holds (NULL-safe, idempotent). */
void viv_cli_model_free(viv_cli_model *m);
/**
 * Build `m->model` and `m->response` from the options: parameter file,
 * then every --set (so they override the file), coupling, tolerances and
 * times.  A bad value is a usage error naming the option; a file that
 * cannot be read is a run-time failure.
 * @return VIV_CLI_OK, VIV_CLI_USAGE or VIV_CLI_FAIL (message printed).
 */
int viv_cli_model_setup(const char *cmd, viv_cli_model *m);
/** Usage error unless exactly `want` --ur values were given (0 = at least one). */
int viv_cli_model_need_ur(const char *cmd, const viv_cli_model *m, size_t want);
/** An observation model (viv_mcmc_obs) on m's model at its first --ur, when given. */
int viv_cli_obs_new(const char *cmd, viv_cli_model *m, viv_mcmc_obs **obs);

/* ----------------------------------------------------------------- output */

/** Where a command writes its CSV, and whether it shows progress (do not copy one). */
typedef struct viv_cli_output {
    const char *path; /**< -o FILE, NULL for stdout */
    int quiet, progress;
    FILE *fp;         /**< open while writing */
    vivp_atomic_file file; /**< while open on a file: its temporary beside the target */
    /**
     * -o FILE, --quiet, --progress, in this order: `options + 1` is the
     * table without -o, for commands that write files of their own.
     */
    viv_cli_option options[4];
} viv_cli_output;

/** Set `o` up for `path` (NULL: stdout) and fill its option table `o->options`. */
void viv_cli_output_init(viv_cli_output *o, const char *path);

/**
 * Open the output: stdout, or a temporary file beside `path` (`path` is
 * copied; it need not outlive this call).  Returns VIV_CLI_OK or
 * VIV_CLI_FAIL (message printed).
 */
int viv_cli_output_open(const char *cmd, viv_cli_output *o);
/**
 * Finish the output: when `status` is VIV_CLI_OK, flush, close and rename
 * the temporary file to `path` (a write error turns into VIV_CLI_FAIL);
 * otherwise remove it, so a failed run leaves no file.  Returns the final
 * status.
 */
int viv_cli_output_close(const char *cmd, viv_cli_output *o, int status);

/** Write one CSV number (%.17g, NaN as "nan"), preceded by a comma unless `first`. */
void viv_cli_csv_number(FILE *fp, double v, int first);
/** Write a row of `n` numbers and a newline. */
void viv_cli_csv_row(FILE *fp, const double *v, size_t n);

/**
 * The start of a command that runs the model: initialise `m` and `o`,
 * parse the model options, the command's own options `own` (NULL-name
 * terminated; may be NULL) and the output options, require `nur` --ur
 * values (0: at least one), then viv_cli_model_setup().  `uses_window` 0
 * says the command ignores --window (it is then clamped to --t-end).
 * Call viv_cli_model_free(m) afterwards in every case.
 * @return 0, -1 after --help, VIV_CLI_USAGE or VIV_CLI_FAIL (message printed).
 */
int viv_cli_model_begin(const viv_cli_command *cmd, int argc, char **argv,
                        const viv_cli_option *own, size_t nur, int uses_window,
                        viv_cli_model *m, viv_cli_output *o);

/* --------------------------------------------------------------- progress */

/** A bar on stderr: with --progress, or when stderr is a terminal; never with --quiet. */
typedef struct viv_cli_progress {
    int on;
    size_t total, done;
    const char *label;
} viv_cli_progress;

/** Start a bar for `total` units of work. */
void viv_cli_progress_start(viv_cli_progress *p, const viv_cli_output *o, const char *label,
                            size_t total);
/** `done` more units finished. */
void viv_cli_progress_add(viv_cli_progress *p, size_t done);
/** Finish the bar (clears the line). */
void viv_cli_progress_end(viv_cli_progress *p);

/** Wall-clock seconds (monotonic), for the run times the tool reports. */
double viv_cli_seconds(void);
/** OpenMP's default number of threads (1 without OpenMP). */
int viv_cli_max_threads(void);

/**
 * viv_response_sweep() over `ur[0..n-1]` in chunks, moving `bar` after
 * each (every chunk is itself a parallel sweep; the rows do not depend on
 * the chunking).  Returns VIV_CLI_OK or VIV_CLI_FAIL naming the failed U_r.
 */
int viv_cli_sweep(const char *cmd, viv_response *r, const viv_model *model, const double *ur,
                  size_t n, double *out, viv_cli_progress *bar);

#endif /* VIV_CLI_H */
