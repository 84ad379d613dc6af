/* ds_utf8: what counts as text, one rule for every reader and writer. */
#ifndef DS_UTF8_H
#define DS_UTF8_H

#include <stddef.h>

/* Length (1 to 4) of the valid UTF-8 sequence at s, of which avail bytes
 * may be read, or 0 when none starts there (RFC 3629: no overlong forms, no
 * surrogates, nothing above U+10FFFF).  The bytes are checked in order and
 * a NUL is never a continuation byte, so for a NUL-terminated string avail
 * may be 4 whatever its length. */
size_t ds_utf8_length(const unsigned char *s, size_t avail);

#endif
