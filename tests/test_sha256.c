/* ds_sha256 against the FIPS 180-4 examples (NIST CSRC "SHA256.pdf": "abc",
 * the 448- and 896-bit messages), the SHAVS short messages of 0, 8 and 64
 * bits, and one million 'a'; then incremental updates split at every
 * offset, which must give the one-shot digest (the padding edges at 55, 56
 * and 64 bytes included). */
#include <stdlib.h>
#include <string.h>

#include "ds_sha256.h"
#include "ds_test.h"

static int hex_of(const void *data, size_t len, const char *expect) {
    unsigned char d[DS_SHA256_BYTES];
    char hex[DS_SHA256_HEX];
    ds_sha256_digest(data, len, d);
    ds_sha256_hex(d, hex);
    if (strcmp(hex, expect) != 0) {
        fprintf(stderr, "  got    %s\n  expect %s\n", hex, expect);
        return 0;
    }
    return 1;
}

int main(void) {
    CHECK(hex_of("abc", 3, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"));
    CHECK(hex_of("", 0, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"));
    const char *m448 = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    CHECK(hex_of(m448, strlen(m448),
                 "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1"));
    const char *m896 = "abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmno"
                       "ijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu";
    CHECK(hex_of(m896, strlen(m896),
                 "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1"));
    const unsigned char d3[] = {0xd3};
    CHECK(hex_of(d3, 1, "28969cdfa74a12c82f3bad960b0b000aca2ac329deea5c2328ebc6f2ba9802c1"));
    const unsigned char m64[] = {0x57, 0x38, 0xc9, 0x29, 0xc4, 0xf4, 0xcc, 0xb6};
    CHECK(hex_of(m64, 8, "963bb88f27f512777aab6c8b1a02c70ec0ad651d428f870036e1917120fb48bf"));

    /* a million 'a', fed in uneven pieces */
    char *a = malloc(1000000);
    CHECK(a != NULL);
    if (a) {
        memset(a, 'a', 1000000);
        CHECK(
            hex_of(a, 1000000, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0"));
        ds_sha256 s;
        ds_sha256_init(&s);
        for (size_t off = 0, step = 1; off < 1000000; off += step, step = step * 3 % 1021 + 1)
            ds_sha256_update(&s, a + off, off + step > 1000000 ? 1000000 - off : step);
        unsigned char d[DS_SHA256_BYTES];
        char hex[DS_SHA256_HEX];
        ds_sha256_final(&s, d);
        ds_sha256_hex(d, hex);
        CHECK(strcmp(hex, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0") == 0);
        free(a);
    }

    /* every length up to 130 bytes, split at every offset */
    unsigned char msg[130];
    for (int i = 0; i < 130; i++) msg[i] = (unsigned char)(i * 37 + 11);
    int mismatches = 0;
    for (size_t len = 0; len <= sizeof msg; len++) {
        unsigned char one[DS_SHA256_BYTES];
        ds_sha256_digest(msg, len, one);
        for (size_t cut = 0; cut <= len; cut++) {
            ds_sha256 s;
            unsigned char two[DS_SHA256_BYTES];
            ds_sha256_init(&s);
            ds_sha256_update(&s, msg, cut);
            ds_sha256_update(&s, msg + cut, len - cut);
            ds_sha256_final(&s, two);
            mismatches += memcmp(one, two, sizeof one) != 0;
        }
    }
    CHECK(mismatches == 0);
    /* the digests of different lengths differ (the length is in the padding) */
    unsigned char x55[DS_SHA256_BYTES], x56[DS_SHA256_BYTES];
    ds_sha256_digest(msg, 55, x55);
    ds_sha256_digest(msg, 56, x56);
    CHECK(memcmp(x55, x56, sizeof x55) != 0);
    return ds_test_finish();
}
