/* drillscope: command-line program; one subcommand per job. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <malloc.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "ds_gl.h"
#include "drillscope/ds_version.h"

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
    /* 1: the command places the GL driver's shader cache in its output
     * directory itself; every other command turns the cache off, since
     * nothing is written outside the output directory */
    int own_shader_cache;
} command;

static const command COMMANDS[] = {
    {"params", ds_cmd_params, "print physical parameters, scales and Table 1 groups", 0},
    {"simulate", ds_cmd_simulate, "run one scenario; write its samples (CSV) and averages (JSON)",
     0},
    {"keys", ds_cmd_keys, "list every configuration key with unit, default and range", 0},
    {"report", ds_cmd_report, "reproduce the paper: figures, table, animations, index.html", 1},
    {"merge", ds_cmd_merge, "assemble a report from the parts of sharded runs", 0},
    {"animate", ds_cmd_animate, "render composite frames of the BHA, profile and plots as PNGs", 0},
    {"bench", ds_cmd_bench, "measure simulation and rendering speed", 0},
    {"plot", ds_cmd_plot, "run one scenario; write its time-series figure and E-S diagram", 0},
    {"compare", ds_cmd_compare, "compare a report with a baseline (or hash file); diff page, JUnit",
     0},
    {"map", ds_cmd_map, "map metrics over two configuration keys: heatmaps, CSV, JSON", 0},
    {"stability", ds_cmd_stability,
     "characteristic roots of nominal drilling: growth, frequency, mode", 0},
};
static const int N_COMMANDS = (int)(sizeof COMMANDS / sizeof COMMANDS[0]);

static void usage(FILE *out) {
    fprintf(out, "usage: drillscope COMMAND [OPTIONS]\n"
                 "\n"
                 "Drillstring dynamics with and without an antistall tool (Vromen et al.):\n"
                 "simulation, figures, animations and a report, rendered offscreen.\n"
                 "\n"
                 "commands:\n");
    for (int i = 0; i < N_COMMANDS; i++)
        fprintf(out, "  %-10s %s\n", COMMANDS[i].name, COMMANDS[i].summary);
    fprintf(out, "\n"
                 "'drillscope COMMAND --help' describes a command.  --version prints the version.\n"
                 "\n"
                 "exit status: 0 success; 1 a simulation left the model's domain or a scenario\n"
                 "failed; 2 bad command line or configuration; 3 an output could not be written;\n"
                 "4 no OpenGL/OSMesa context; 130 interrupted (SIGINT, SIGTERM, SIGHUP).\n");
}

/* What a command printed must have arrived (`params --json > /dev/full`):
 * a failed flush or close of stdout is a failed output, exit 3. */
static int close_stdout(int rc) {
    errno = 0;
    int failed = fflush(stdout) != 0 || ferror(stdout);
    int e = errno;
    if (fclose(stdout) != 0 && !failed) failed = 1, e = errno;
    if (!failed) return rc;
    fprintf(stderr, "drillscope: stdout: write failed: %s\n", strerror(e ? e : EIO));
    return rc == DS_EXIT_OK || rc == DS_EXIT_FAILED ? DS_EXIT_IO : rc;
}

int main(int argc, char **argv) {
    /* a file size limit must fail the write (EFBIG, reported), not kill us */
    signal(SIGXFSZ, SIG_IGN);
    /* Every frame and figure frees and reallocates the same multi-megabyte
     * buffers (llvmpipe's vertex storage, PNG data, the scratch of
     * figures).  Above glibc's mmap
     * threshold each one would come back as fresh pages, page-faulted in
     * again on every image.  Keeping such blocks in the heap reuses them. */
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    if (argc < 2) {
        usage(stderr);
        return DS_EXIT_USAGE;
    }
    if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "version") == 0) {
        printf("drillscope %s\n", DRILLSCOPE_VERSION);
        return close_stdout(DS_EXIT_OK);
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return close_stdout(DS_EXIT_OK);
    }
    for (int i = 0; i < N_COMMANDS; i++)
        if (strcmp(argv[1], COMMANDS[i].name) == 0) {
            if (!COMMANDS[i].own_shader_cache) ds_gl_disk_cache_off();
            return close_stdout(COMMANDS[i].run(argc - 1, argv + 1));
        }
    fprintf(stderr, "drillscope: unknown command '%s'\n\n", argv[1]);
    usage(stderr);
    return DS_EXIT_USAGE;
}
