/* viv params: every model parameter with unit, default and valid range. */
#include "cli.h"

static void write_params(FILE *fp)
{
    fputs("name,unit,default,min,max\n", fp);
    for (int i = 0; i < viv_model_param_count(); i++) {
        const char *name, *unit;
        double def, min, max;
        int min_open;
        viv_model_param_info(i, &name, &unit, &def, &min, &min_open, &max);
        /* An open lower bound (> 0) is still printed as its bound. */
        fprintf(fp, "%s,%s", name, unit);
        double row[3] = {def, min, max};
        for (int k = 0; k < 3; k++)
            viv_cli_csv_number(fp, row[k], 0);
        fputc('\n', fp);
    }
}

static int params(const viv_cli_command *cmd, int argc, char **argv)
{
    viv_cli_output o;
    viv_cli_output_init(&o, NULL);
    const viv_cli_option *const tables[] = {o.options, NULL};
    int rc = viv_cli_parse(cmd, argc, argv, tables, 0, NULL);
    if (rc == 0 && (rc = viv_cli_output_open(cmd->name, &o)) == 0) {
        write_params(o.fp);
        rc = viv_cli_output_close(cmd->name, &o, VIV_CLI_OK);
    }
    return rc < 0 ? VIV_CLI_OK : rc;
}

const viv_cli_command viv_cmd_params = {
    "params", "list the model parameters: name,unit,default,min,max", "[-o FILE]", params};
