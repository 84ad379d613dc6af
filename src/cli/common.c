/* cli/common: option parsing and scenario loading shared by subcommands. */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "ds_file.h"

int ds_cli_exit_code(int status) {
    switch (status) {
    case DS_OK: return DS_EXIT_OK;
    case DS_STOP_BIT_BOUNCE:
    case DS_STOP_BACKWARD_ROTATION:
    case DS_STOP_NONFINITE: return DS_EXIT_FAILED;
    case DS_STOP_INTERRUPTED: return DS_EXIT_INTERRUPTED;
    case DS_ERR_USAGE:
    case DS_ERR_CONFIG:
    case DS_ERR_RANGE: return DS_EXIT_USAGE;
    case DS_ERR_IO: return DS_EXIT_IO;
    case DS_ERR_GL: return DS_EXIT_GL;
    default: return DS_EXIT_FAILED;
    }
}

void ds_cli_error(const char *command, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "drillscope %s: ", command);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

const char *ds_cli_value(int argc, char **argv, int *i, const char *command) {
    if (*i + 1 >= argc) {
        ds_cli_error(command, "%s needs a value", argv[*i]);
        return NULL;
    }
    return argv[++*i];
}

const char *ds_cli_path(int argc, char **argv, int *i, const char *command) {
    const char *v = ds_cli_value(argc, argv, i, command);
    if (v && ds_path_blank(v)) {
        ds_cli_error(command, "%s needs a path, got '%s'", argv[*i - 1], v);
        return NULL;
    }
    return v;
}

int ds_cli_common_arg(ds_cli_common *c, int argc, char **argv, int *i, const char *command) {
    const char *a = argv[*i];
    if (strcmp(a, "--scenario") == 0) {
        if (!(c->scenario = ds_cli_value(argc, argv, i, command))) return -1;
        return 1;
    }
    if (strcmp(a, "--set") == 0) {
        const char *v = ds_cli_value(argc, argv, i, command);
        if (!v) return -1;
        if (c->n_sets >= DS_CLI_MAX_SETS) {
            ds_cli_error(command, "more than %d --set options", DS_CLI_MAX_SETS);
            return -1;
        }
        c->sets[c->n_sets++] = v;
        return 1;
    }
    if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0) {
        c->quiet = 1;
        return 1;
    }
    if (a[0] != '-' || strcmp(a, "-") == 0) {
        if (ds_path_blank(a)) {
            ds_cli_error(command, "the configuration path '%s' is empty", a);
            return -1;
        }
        if (c->config) {
            ds_cli_error(command, "unexpected argument '%s' (the config is '%s')", a, c->config);
            return -1;
        }
        c->config = a;
        return 1;
    }
    return 0;
}

/* The configurations: in a build tree beside the program (EXE_DIR/share/drillscope,
 * where CMake copies them), in an install beside it (PREFIX/bin/../share/drillscope,
 * so a relocated install finds its own), then where CMake installed them. */
enum { DATA_DIRS = 3 };
static int data_dirs(char dirs[DATA_DIRS][DS_CLI_PATH_MAX]) {
    static const char *const beside[] = {"/share/drillscope", "/../share/drillscope"};
    int n = 0;
    char exe[DS_CLI_PATH_MAX];
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len > 0) {
        exe[len] = '\0';
        char *slash = strrchr(exe, '/');
        if (slash) {
            *slash = '\0';
            for (int i = 0; i < 2; i++) {
                int w = snprintf(dirs[n], DS_CLI_PATH_MAX, "%s%s", exe, beside[i]);
                if (w > 0 && w < DS_CLI_PATH_MAX) n++;
            }
        }
    }
    snprintf(dirs[n++], DS_CLI_PATH_MAX, "%s", DS_INSTALL_DATADIR);
    return n;
}

int ds_cli_find_config(const char *name, char *path) {
    struct stat st;
    if (stat(name, &st) == 0 || strchr(name, '/')) {
        snprintf(path, DS_CLI_PATH_MAX, "%s", name);
        return 0;
    }
    char dirs[DATA_DIRS][DS_CLI_PATH_MAX];
    int n = data_dirs(dirs);
    size_t len = strlen(name);
    const char *suffix = len > 4 && strcmp(name + len - 4, ".ini") == 0 ? "" : ".ini";
    for (int i = 0; i < n; i++) {
        int w = snprintf(path, DS_CLI_PATH_MAX, "%s/%s%s", dirs[i], name, suffix);
        if (w > 0 && w < DS_CLI_PATH_MAX && stat(path, &st) == 0) return 0;
    }
    fprintf(stderr, "%s: no such file (looked in the current directory", name);
    for (int i = 0; i < n; i++) fprintf(stderr, "%s%s", i + 1 < n ? ", " : " and ", dirs[i]);
    fprintf(stderr, ")\n");
    return DS_EXIT_USAGE;
}

int ds_cli_load_scenario(const ds_cli_common *c, ds_scenario *out) {
    ds_config *cfg = NULL;
    ds_error err;
    char path[DS_CLI_PATH_MAX];
    if (ds_cli_find_config(c->config, path) != 0) return DS_EXIT_USAGE;
    int rc = ds_config_load(path, &cfg, &err);
    if (rc == DS_OK) rc = ds_config_resolve(cfg, c->scenario, c->sets, c->n_sets, out, &err);
    ds_config_free(cfg);
    if (rc != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        return DS_EXIT_USAGE; /* unreadable, malformed or out of range: bad input */
    }
    return 0;
}

/* The program's one piece of process-wide state: a signal handler can only
 * talk through a static flag.  Work polls it through a const pointer. */
static volatile sig_atomic_t interrupted;

static void on_signal(int sig) {
    (void)sig;
    interrupted = 1;
}

const volatile int *ds_cli_interrupt_flag(void) {
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    /* a closed terminal or ssh session: stop as cleanly as on ^C */
    sigaction(SIGHUP, &sa, NULL);
    return (const volatile int *)&interrupted;
}
