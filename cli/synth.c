/* Deterministic synthetic images: a seeded generator for the benchmark plane,
 * the demo's default scene and the warp benchmark's checkerboard. */
#include "cli.h"

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* splitmix64: small, seedable, the same sequence on every platform. */
static uint64_t next_u64(cli_rng *rng)
{
    uint64_t z = (rng->state += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

void cli_rng_seed(cli_rng *rng, uint64_t seed)
{
    rng->state = seed;
}

double cli_rng_uniform(cli_rng *rng)
{
    return (double)(next_u64(rng) >> 11) * (1.0 / 9007199254740992.0);
}

static float clamp01(double v)
{
    return (float)(v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v));
}

/* Four quadrants over a soft colour gradient: a checkerboard (sharp edges),
 * smooth sinusoidal colour ramps, a zone plate (every frequency up to
 * Nyquist) and concentric rings; a little seeded noise everywhere. */
void cli_demo_scene(float *rgb, size_t width, size_t height)
{
    cli_rng rng;
    size_t x, y;
    const double cell = (double)(width < height ? width : height) / 16.0;
    cli_rng_seed(&rng, 20240611u);
    for (y = 0; y < height; ++y) {
        for (x = 0; x < width; ++x) {
            const double u = ((double)x + 0.5) / (double)width;
            const double v = ((double)y + 0.5) / (double)height;
            double r = 0.15 + 0.2 * u, g = 0.15 + 0.2 * v, b = 0.3 - 0.15 * u * v;
            float *p = rgb + 3 * (y * width + x);
            if (u < 0.5 && v < 0.5) {
                const int check = ((int)floor((double)x / cell) + (int)floor((double)y / cell)) & 1;
                r += check ? 0.6 : 0.05;
                g += check ? 0.55 : 0.1;
                b += check ? 0.3 : 0.45;
            } else if (u >= 0.5 && v < 0.5) {
                r += 0.3 + 0.3 * sin(2.0 * M_PI * 2.0 * u);
                g += 0.3 + 0.3 * cos(2.0 * M_PI * 3.0 * v);
                b += 0.3 + 0.3 * sin(2.0 * M_PI * (u + v));
            } else if (u < 0.5) {
                /* Zone plate centred in its quadrant: the phase grows with r^2, so
                 * the local frequency rises to half of Nyquist at radius rmax. */
                const double dx = (double)x - 0.25 * (double)width;
                const double dy = (double)y - 0.75 * (double)height;
                const double rmax = 0.25 * (double)(width < height ? width : height);
                const double z = 0.5 + 0.5 * cos(M_PI * 0.25 * (dx * dx + dy * dy) / rmax);
                r += 0.55 * z;
                g += 0.55 * z;
                b += 0.55 * z;
            } else {
                const double dx = u - 0.75, dy = v - 0.75;
                const double rad = sqrt(dx * dx + dy * dy);
                const double ring = 0.5 + 0.5 * cos(2.0 * M_PI * 12.0 * rad);
                r += 0.5 * ring;
                g += 0.25 * ring;
                b += 0.5 * (1.0 - ring);
            }
            r += 0.04 * (cli_rng_uniform(&rng) - 0.5);
            g += 0.04 * (cli_rng_uniform(&rng) - 0.5);
            b += 0.04 * (cli_rng_uniform(&rng) - 0.5);
            p[0] = clamp01(r);
            p[1] = clamp01(g);
            p[2] = clamp01(b);
        }
    }
}

/* Each square's colour is drawn once, in row-major order of the squares; light
 * squares take it in [0.55, 0.95), dark ones in [0.05, 0.45). */
void cli_checker_texture(float *rgb, size_t side, size_t cells, uint64_t seed)
{
    cli_rng rng;
    size_t x, y, cx, cy, c;
    float colour[3];
    if (cells == 0)
        cells = 1;
    cli_rng_seed(&rng, seed);
    for (cy = 0; cy < cells; ++cy) {
        const size_t y0 = cy * side / cells, y1 = (cy + 1) * side / cells;
        for (cx = 0; cx < cells; ++cx) {
            const size_t x0 = cx * side / cells, x1 = (cx + 1) * side / cells;
            const double base = ((cx + cy) & 1) ? 0.05 : 0.55;
            for (c = 0; c < 3; ++c)
                colour[c] = (float)(base + 0.4 * cli_rng_uniform(&rng));
            for (y = y0; y < y1; ++y)
                for (x = x0; x < x1; ++x)
                    for (c = 0; c < 3; ++c)
                        rgb[3 * (y * side + x) + c] = colour[c];
        }
    }
}
