/* ds_sha256: SHA-256 (FIPS 180-4), incremental and one-shot, with a hex
 * form of the digest.  Used by `drillscope compare --hashes` to check
 * outputs against a few kilobytes of digests instead of baseline files. */
#ifndef DS_SHA256_H
#define DS_SHA256_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { DS_SHA256_BYTES = 32, DS_SHA256_HEX = 65 /* 64 digits and the NUL */ };

typedef struct ds_sha256 {
    uint32_t h[8];
    uint64_t length; /* bytes hashed so far */
    unsigned char block[64];
    size_t fill; /* bytes waiting in block */
} ds_sha256;

void ds_sha256_init(ds_sha256 *s);
void ds_sha256_update(ds_sha256 *s, const void *data, size_t len);
/* Writes the digest; s must be initialised again before reuse. */
void ds_sha256_final(ds_sha256 *s, unsigned char digest[DS_SHA256_BYTES]);

/* One call: digest of len bytes. */
void ds_sha256_digest(const void *data, size_t len, unsigned char digest[DS_SHA256_BYTES]);
/* Lower-case hexadecimal, NUL-terminated. */
void ds_sha256_hex(const unsigned char digest[DS_SHA256_BYTES], char hex[DS_SHA256_HEX]);

#ifdef __cplusplus
}
#endif
#endif
