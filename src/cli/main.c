/* drillscope command-line program: subcommands over the library. */
#include <stdio.h>
#include <string.h>

int main(int argc, char **argv) {
    if (argc > 1 && strcmp(argv[1], "--version") == 0) {
        printf("drillscope %s\n", DS_VERSION);
        return 0;
    }
    fprintf(stderr, "usage: drillscope COMMAND ...\n");
    return 2;
}
