/* html: text escaped for the pages drillscope writes (HTML, and XML for
 * JUnit). */
#include "ds_html.h"

#include "ds_utf8.h"

void ds_html_text(FILE *fp, const char *s) {
    const unsigned char *p = (const unsigned char *)(s ? s : "");
    while (*p) {
        const unsigned char c = *p;
        if (c >= 0x80) {
            const size_t n = ds_utf8_length(p, 4); /* NUL-terminated: 4 is safe */
            if (n)
                fwrite(p, 1, n, fp);
            else
                fputc('?', fp);
            p += n ? n : 1;
            continue;
        }
        switch (c) {
        case '<': fputs("&lt;", fp); break;
        case '>': fputs("&gt;", fp); break;
        case '&': fputs("&amp;", fp); break;
        case '"': fputs("&quot;", fp); break;
        case '\'': fputs("&#39;", fp); break;
        default: fputc(c < 0x20 && c != '\t' && c != '\n' ? '?' : c, fp);
        }
        p++;
    }
}
