/* progress: a bar with counts and ETA on a terminal, one plain line per
 * stage change (and every 10 %) otherwise, nothing with --quiet. */
#ifndef DS_CLI_PROGRESS_H
#define DS_CLI_PROGRESS_H

typedef struct ds_progress {
    int quiet, tty;
    double start; /* of the current stage */
    char stage[32];
    int last_decile;
} ds_progress;

void ds_progress_init(ds_progress *p, int quiet);
/* Matches ds_report_progress_fn. */
void ds_progress_update(const char *stage, int done, int total, void *user);
/* Matches ds_report_warning_fn: "drillscope: warning: LINE" on stderr, even
 * with --quiet, on a line of its own (the bar redraws below it). */
void ds_progress_warning(const char *line, void *user);
/* Ends the bar's line (terminal). */
void ds_progress_finish(ds_progress *p);

#endif
