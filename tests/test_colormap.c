/* ds_colormap: CIELAB lightness L* (computed here from sRGB with the
 * standard formulas) rises monotonically along viridis and towards the
 * light centre of the cool-warm map on both sides; ends and centre are
 * the published colours; ranges, log-symmetric positions and no-data. */
#include <math.h>
#include <string.h>

#include "ds_colormap.h"
#include "ds_test.h"

/* L* of an sRGB colour (IEC 61966-2-1 linearisation, D65 luminance). */
static double lightness(ds_rgba c) {
    const double ch[3] = {(double)c.r, (double)c.g, (double)c.b};
    double lin[3];
    for (int k = 0; k < 3; k++)
        lin[k] = ch[k] <= 0.04045 ? ch[k] / 12.92 : pow((ch[k] + 0.055) / 1.055, 2.4);
    const double y = 0.2126729 * lin[0] + 0.7151522 * lin[1] + 0.0721750 * lin[2];
    const double d = 6.0 / 29.0;
    const double f = y > d * d * d ? cbrt(y) : y / (3 * d * d) + 4.0 / 29.0;
    return 116.0 * f - 16.0;
}

static int near_rgb(ds_rgba c, double r, double g, double b, double tol) {
    return fabs((double)c.r - r) <= tol && fabs((double)c.g - g) <= tol &&
           fabs((double)c.b - b) <= tol;
}

static void test_viridis(void) {
    ds_error err;
    ds_colormap m;
    CHECK(ds_colormap_sequential(10, 20, 0, &m, &err) == DS_OK);
    /* the published ends and middle entry */
    CHECK(near_rgb(ds_colormap_at(&m, 0), 0.267004, 0.004874, 0.329415, 1e-6));
    CHECK(near_rgb(ds_colormap_at(&m, 1), 0.993248, 0.906157, 0.143936, 1e-6));
    CHECK(near_rgb(ds_colormap_at(&m, 128.0 / 255.0), 0.127568, 0.566949, 0.550556, 1e-5));
    CHECK(near_rgb(ds_colormap_color(&m, 10), 0.267004, 0.004874, 0.329415, 1e-6));
    CHECK(near_rgb(ds_colormap_color(&m, 20), 0.993248, 0.906157, 0.143936, 1e-6));
    CHECK(near_rgb(ds_colormap_color(&m, -1e9), 0.267004, 0.004874, 0.329415, 1e-6)); /* clamped */
    CHECK(near_rgb(ds_colormap_color(&m, 1e9), 0.993248, 0.906157, 0.143936, 1e-6));
    CHECK_NEAR(ds_colormap_position(&m, 12.5), 0.25, 1e-12);
    /* L* rises strictly along the whole map, from about 15 to about 91 */
    const int n = 4096;
    double prev = lightness(ds_colormap_at(&m, 0)), worst = HUGE_VAL;
    CHECK_NEAR(prev, 15.5, 1.0);
    for (int i = 1; i <= n; i++) {
        const double l = lightness(ds_colormap_at(&m, (double)i / n));
        worst = fmin(worst, l - prev);
        prev = l;
    }
    CHECK(worst > 0);
    CHECK_NEAR(prev, 91.0, 1.0);
    /* the table is smooth: a mistyped entry would show as a kink */
    double kink = 0;
    for (int k = 1; k < 255; k++) {
        ds_rgba a = ds_colormap_at(&m, (k - 1) / 255.0), b = ds_colormap_at(&m, k / 255.0),
                c = ds_colormap_at(&m, (k + 1) / 255.0);
        kink = fmax(kink, fabs((double)(a.r - 2 * b.r + c.r)));
        kink = fmax(kink, fabs((double)(a.g - 2 * b.g + c.g)));
        kink = fmax(kink, fabs((double)(a.b - 2 * b.b + c.b)));
    }
    CHECK(kink < 1.5e-3);
    /* log: a decade is a decade */
    CHECK(ds_colormap_sequential(1e5, 1e7, 1, &m, &err) == DS_OK);
    CHECK_NEAR(ds_colormap_position(&m, 1e6), 0.5, 1e-12);
    CHECK(isnan(ds_colormap_position(&m, 0)) && isnan(ds_colormap_position(&m, -3)));
}

static void test_coolwarm(void) {
    ds_error err;
    ds_colormap m;
    CHECK(ds_colormap_diverging(-1, 0, 1, 0, &m, &err) == DS_OK);
    /* Moreland's end colours and the neutral grey of L* = 88 between them */
    ds_rgba lo = ds_colormap_at(&m, 0), hi = ds_colormap_at(&m, 1), mid = ds_colormap_at(&m, 0.5);
    CHECK(near_rgb(lo, 59 / 255.0, 76 / 255.0, 192 / 255.0, 1e-6));
    CHECK(near_rgb(hi, 180 / 255.0, 4 / 255.0, 38 / 255.0, 1e-6));
    CHECK_NEAR(lightness(mid), 88.0, 1e-4); /* ds_rgba holds floats */
    CHECK(near_rgb(mid, (double)mid.r, (double)mid.r, (double)mid.r, 1e-6)); /* a grey: r = g = b */
    CHECK(lo.b > lo.r + 0.4f && hi.r > hi.b + 0.4f); /* low blue, high red */
    CHECK_NEAR(lightness(lo), lightness(hi), 0.5);   /* equal ends */
    CHECK(lightness(lo) < 40);
    /* L* rises from either end to the centre */
    const int n = 2048;
    double worst_up = HUGE_VAL, worst_down = HUGE_VAL;
    double prev = lightness(lo);
    for (int i = 1; i <= n; i++) {
        const double t = (double)i / n, l = lightness(ds_colormap_at(&m, t));
        if (t <= 0.5)
            worst_up = fmin(worst_up, l - prev);
        else
            worst_down = fmin(worst_down, prev - l);
        prev = l;
    }
    CHECK(worst_up > 0 && worst_down > 0);
    /* values: the centre is neutral, the ends clamp */
    CHECK_NEAR(ds_colormap_position(&m, 0), 0.5, 1e-15);
    CHECK(near_rgb(ds_colormap_color(&m, 0), (double)mid.r, (double)mid.g, (double)mid.b, 1e-7));
    CHECK(near_rgb(ds_colormap_color(&m, 5), (double)hi.r, (double)hi.g, (double)hi.b, 1e-7));
    /* an asymmetric range: symmetric colours, the nearer end lighter */
    CHECK(ds_colormap_diverging(0, 1, 4, 0, &m, &err) == DS_OK);
    CHECK_NEAR(ds_colormap_position(&m, 4), 1.0, 1e-15);
    CHECK_NEAR(ds_colormap_position(&m, 0), 1.0 / 3.0, 1e-15);
    CHECK_NEAR(ds_colormap_position(&m, 2), 1 - ds_colormap_position(&m, 0), 1e-15);
    CHECK_NEAR(ds_colormap_bar_position(&m, 1), 0.25, 1e-15);
    /* symmetric in log(gain): 2 and 1/2, 1.25 and 0.8 mirror each other */
    CHECK(ds_colormap_diverging(0.8, 1, 2, 1, &m, &err) == DS_OK);
    CHECK_NEAR(ds_colormap_position(&m, 1), 0.5, 1e-15);
    CHECK_NEAR(ds_colormap_position(&m, 2), 1.0, 1e-15);
    CHECK_NEAR(ds_colormap_position(&m, 0.5), 0.0, 1e-15); /* beyond lo: clamped */
    CHECK_NEAR(ds_colormap_position(&m, 0.8), 1 - ds_colormap_position(&m, 1.25), 1e-12);
    CHECK_NEAR(lightness(ds_colormap_color(&m, 0.8)), lightness(ds_colormap_color(&m, 1.25)), 0.5);
    CHECK_NEAR(ds_colormap_bar_position(&m, 0.8), 0.0, 1e-15);
    CHECK_NEAR(ds_colormap_bar_position(&m, sqrt(1.6)), 0.5, 1e-12);
}

static void test_nodata_and_errors(void) {
    ds_error err;
    ds_colormap m;
    CHECK(ds_colormap_sequential(0, 1, 0, &m, &err) == DS_OK);
    ds_rgba c = ds_colormap_color(&m, (double)NAN);
    CHECK(c.r == 1 && c.g == 1 && c.b == 1 && c.a == 1); /* white by default */
    m.nodata = ds_rgb_hex(0x123456, 0.5f);
    c = ds_colormap_color(&m, (double)NAN);
    CHECK(memcmp(&c, &m.nodata, sizeof c) == 0);
    CHECK(isnan(ds_colormap_position(&m, (double)NAN)));
    c = ds_colormap_at(&m, (double)NAN);
    CHECK(memcmp(&c, &m.nodata, sizeof c) == 0);
    CHECK(ds_colormap_diverging(0.5, 1, 2, 1, &m, &err) == DS_OK);
    c = ds_colormap_color(&m, -1); /* log of a negative value: no data */
    CHECK(c.r == 1 && c.g == 1 && c.b == 1);
    /* refused ranges, with a message */
    CHECK(ds_colormap_sequential(1, 1, 0, &m, &err) == DS_ERR_RANGE &&
          strstr(err.message, "[1, 1]"));
    CHECK(ds_colormap_sequential(2, 1, 0, &m, &err) == DS_ERR_RANGE);
    CHECK(ds_colormap_sequential(0, (double)NAN, 0, &m, &err) == DS_ERR_RANGE);
    CHECK(ds_colormap_sequential(0, 10, 1, &m, &err) == DS_ERR_RANGE &&
          strstr(err.message, "positive"));
    CHECK(ds_colormap_diverging(0, 3, 2, 0, &m, &err) == DS_ERR_RANGE &&
          strstr(err.message, "centre"));
    CHECK(ds_colormap_diverging(-1, 0, 1, 1, &m, &err) == DS_ERR_RANGE);
}

int main(void) {
    test_viridis();
    test_coolwarm();
    test_nodata_and_errors();
    return ds_test_finish();
}
