/* ds_compare_report: what `drillscope compare` writes into DIFF, every file
 * atomically (ds_afile):
 *   index.html    one self-contained page (inline style and script, no
 *                 external asset): a summary, then the failures, what differs
 *                 within tolerance, what passed, what was ignored; each
 *                 differing image as baseline | new | difference;
 *   junit.xml     one testcase per image, table, JSON value and whole file;
 *   summary.json  the same results as numbers;
 *   baseline/ new/ diff/  copies of the differing images and their
 *                 difference images, so that DIFF stands on its own when it
 *                 is uploaded alone. */
#ifndef DS_COMPARE_REPORT_H
#define DS_COMPARE_REPORT_H

#include "drillscope/ds_error.h"
#include "ds_compare.h"

#ifdef __cplusplus
extern "C" {
#endif

/* DS_OK when diff_dir may be written: it does not exist, is empty, or holds
 * an earlier compare output (its summary.json says so); DS_ERR_USAGE
 * otherwise, so that compare never overwrites a directory it did not make. */
int ds_compare_report_check(const char *diff_dir, ds_error *err);

/* Writes everything above into diff_dir (created if missing; the image
 * copies of an earlier output are removed first).  command is the command
 * line shown on the page (may be NULL).  DS_ERR_IO naming the file that
 * could not be written. */
int ds_compare_report_write(const ds_compare_options *o, const ds_compare_result *res,
                            const char *diff_dir, const char *command, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
