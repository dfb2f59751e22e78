/*
 * viv: the libviv command line tool (docs/cli.md), over the public API only.
 * Each command lives in its own file; this one only dispatches.  The same
 * sources make viv-mpi (docs/cli.md, "Running under MPI"; dist.h).
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"

/* Every command, in the order `viv help` lists them. */
static const viv_cli_command *const commands[] = {
    &viv_cmd_sweep,
    &viv_cmd_simulate,
    &viv_cmd_params,
    &viv_cmd_synth,
    &viv_cmd_calibrate,
    &viv_cmd_sgc,
    &viv_cmd_surrogate,
    &viv_cmd_study,
};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

static const viv_cli_command *find_command(const char *name)
{
    for (size_t i = 0; i < NCOMMANDS; i++)
        if (strcmp(commands[i]->name, name) == 0)
            return commands[i];
    return NULL;
}

static void print_usage(FILE *fp)
{
    if (!viv_cli_is_root()) /* viv-mpi: rank 0 speaks */
        return;
    fprintf(fp, "usage: viv COMMAND [options]    (viv COMMAND --help for its options)\n"
                "       viv help [COMMAND] | viv --help | viv --version\n\n"
                "Vortex-induced vibration of a cylinder (libviv %s): CSV on standard output.\n\n"
                "commands:\n",
            viv_version_string());
    for (size_t i = 0; i < NCOMMANDS; i++)
        fprintf(fp, "  %-10s %s\n", commands[i]->name, commands[i]->summary);
}

static int unknown_command(const char *name)
{
    char list[256] = "";
    for (size_t i = 0; i < NCOMMANDS; i++) {
        size_t len = strlen(list);
        snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "", commands[i]->name);
    }
    return viv_cli_usage_error(NULL, "unknown command '%s' (valid: %s, help)", name, list);
}

/* `viv help [COMMAND]`. */
static int help(int argc, char **argv)
{
    if (argc < 3) {
        print_usage(stdout);
        return VIV_CLI_OK;
    }
    const viv_cli_command *cmd = find_command(argv[2]);
    if (!cmd)
        return unknown_command(argv[2]);
    static char help_flag[] = "--help";
    char *args[] = {argv[2], help_flag, NULL};
    return cmd->run(cmd, 2, args) == VIV_CLI_OK ? VIV_CLI_OK : VIV_CLI_USAGE;
}

static int run(int argc, char **argv)
{
    if (argc < 2) {
        print_usage(stderr);
        return VIV_CLI_USAGE;
    }
    const char *name = argv[1];
    if (strcmp(name, "--version") == 0) {
        /* The program's headers, then the library it runs with. */
        viv_cli_printf("viv %d.%d.%d (libviv %s)\n", VIV_VERSION_MAJOR, VIV_VERSION_MINOR,
                       VIV_VERSION_PATCH, viv_version_string());
        return VIV_CLI_OK;
    }
    if (strcmp(name, "help") == 0 || strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0)
        return help(argc, argv);
    const viv_cli_command *cmd = find_command(name);
    if (!cmd)
        return unknown_command(name);
    return cmd->run(cmd, argc - 1, argv + 1);
}

/* viv-mpi starts and ends MPI around the command, and every rank exits with the same
 * status (dist.h); in viv these do nothing. */
int main(int argc, char **argv)
{
    if (viv_cli_dist_init(&argc, &argv) != VIV_CLI_OK)
        return VIV_CLI_FAIL;
    return viv_cli_dist_finish(run(argc, argv));
}
