/* cli: what the subcommands share: exit codes, option parsing, loading a
 * scenario with --set overrides, progress/quiet. */
#ifndef DS_CLI_H
#define DS_CLI_H

#include "drillscope/ds_config.h"
#include "drillscope/ds_error.h"

/* Exit codes (documented in README.md and --help). */
enum {
    DS_EXIT_OK = 0,
    DS_EXIT_FAILED = 1,       /* a run left the model's domain, or a scenario failed */
    DS_EXIT_USAGE = 2,        /* bad command line or configuration */
    DS_EXIT_IO = 3,           /* an output could not be written */
    DS_EXIT_GL = 4,           /* no OpenGL/OSMesa context */
    DS_EXIT_INTERRUPTED = 130 /* SIGINT/SIGTERM/SIGHUP */
};

/* Maps a ds_status to an exit code. */
int ds_cli_exit_code(int status);

/* Options every scenario command takes. */
enum { DS_CLI_MAX_SETS = 256 };
typedef struct ds_cli_common {
    const char *config;                /* positional CONFIG */
    const char *scenario;              /* --scenario NAME */
    const char *sets[DS_CLI_MAX_SETS]; /* --set section.key=value */
    int n_sets;
    int quiet; /* --quiet */
} ds_cli_common;

/* Consumes argv[*i] (and its value) if it is a common option or the
 * positional config; returns 1 if consumed, 0 if not, -1 on a usage error
 * (message printed). */
int ds_cli_common_arg(ds_cli_common *c, int argc, char **argv, int *i, const char *command);

enum { DS_CLI_PATH_MAX = 4096 };

/* The configuration file a CONFIG argument names: the path itself when it
 * exists or contains a '/', otherwise share/drillscope/NAME (NAME.ini when NAME lacks
 * the suffix) beside the program (build tree or install) or where it was installed.
 * Fills path (DS_CLI_PATH_MAX bytes) and returns 0; prints an error saying
 * where it looked and returns DS_EXIT_USAGE when it is nowhere. */
int ds_cli_find_config(const char *name, char *path);

/* Loads the config (found by ds_cli_find_config) and resolves the scenario; prints the error and
 * returns the exit code on failure (0 on success). */
int ds_cli_load_scenario(const ds_cli_common *c, ds_scenario *out);

/* Prints "drillscope COMMAND: message" to stderr. */
void ds_cli_error(const char *command, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Installs SIGINT/SIGTERM/SIGHUP handlers; the flag turns nonzero on any
 * (pass it as the cancel pointer of long work). */
const volatile int *ds_cli_interrupt_flag(void);

/* The value after an option, or NULL (message printed) if missing. */
const char *ds_cli_value(int argc, char **argv, int *i, const char *command);
/* The same for a path: NULL (message printed) also when it is empty or only
 * white space, which names no file (and "" would make DIR/parts /parts). */
const char *ds_cli_path(int argc, char **argv, int *i, const char *command);

/* Subcommands: each takes argv from its own name on. */
int ds_cmd_params(int argc, char **argv);
int ds_cmd_simulate(int argc, char **argv);
int ds_cmd_keys(int argc, char **argv);
int ds_cmd_bench(int argc, char **argv);
int ds_cmd_animate(int argc, char **argv);
int ds_cmd_report(int argc, char **argv);
int ds_cmd_merge(int argc, char **argv);
int ds_cmd_plot(int argc, char **argv);
int ds_cmd_compare(int argc, char **argv);
int ds_cmd_stability(int argc, char **argv);
int ds_cmd_map(int argc, char **argv);

#endif
