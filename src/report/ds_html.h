/* ds_html: text for the pages drillscope writes, escaped once, one way. */
#ifndef DS_HTML_H
#define DS_HTML_H

#include <stdio.h>

/* Writes s (NULL: nothing) escaped for HTML or XML text and attribute
 * values: & < > " ' as entities; bytes that are not valid UTF-8, and control
 * characters other than tab and newline (which XML 1.0 forbids), as '?'. */
void ds_html_text(FILE *fp, const char *s);

#endif
