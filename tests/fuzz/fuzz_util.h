/* Reading a fuzzer's bytes as the values a harness needs (tests/fuzz/).
 * Past the end every read gives 0, so any input is a complete case. */
#ifndef WT_FUZZ_UTIL_H
#define WT_FUZZ_UTIL_H
#include <stddef.h>
#include <stdint.h>
#include <string.h>

typedef struct fuzz_bytes {
    const uint8_t *p;
    size_t n;
} fuzz_bytes;

static inline uint8_t fuzz_u8(fuzz_bytes *b)
{
    uint8_t v = 0;
    if (b->n > 0) {
        v = *b->p++;
        b->n--;
    }
    return v;
}

/* An integer in [lo, hi]. */
static inline long fuzz_range(fuzz_bytes *b, long lo, long hi)
{
    unsigned long v = (unsigned long)fuzz_u8(b) | (unsigned long)fuzz_u8(b) << 8;
    return lo + (long)(v % (unsigned long)(hi - lo + 1));
}

/* Any bit pattern: NaN, infinities, denormals and all. */
static inline double fuzz_double_bits(fuzz_bytes *b)
{
    uint64_t u = 0;
    double d;
    int i;
    for (i = 0; i < 8; i++)
        u |= (uint64_t)fuzz_u8(b) << (8 * i);
    memcpy(&d, &u, sizeof d);
    return d;
}

static inline float fuzz_float_bits(fuzz_bytes *b)
{
    uint32_t u = 0;
    float f;
    int i;
    for (i = 0; i < 4; i++)
        u |= (uint32_t)fuzz_u8(b) << (8 * i);
    memcpy(&f, &u, sizeof f);
    return f;
}

/* A finite value in [lo, hi], 16 bits of resolution. */
static inline double fuzz_unit(fuzz_bytes *b, double lo, double hi)
{
    return lo + (hi - lo) * (double)fuzz_range(b, 0, 65535) / 65535.0;
}

/* A property broken: say which, with the values, and abort (libFuzzer
 * saves the input). */
#include <stdio.h>
#include <stdlib.h>
static inline void fuzz_fail(const char *why, const double *v, int n)
{
    int i;
    fprintf(stderr, "fuzz: %s:", why);
    for (i = 0; i < n; i++)
        fprintf(stderr, " %.17g", v[i]);
    fputc('\n', stderr);
    abort();
}

#endif
