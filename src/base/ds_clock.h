/* ds_clock: wall-clock seconds from a monotonic clock, for timings and
 * progress (never for anything a result depends on). */
#ifndef DS_CLOCK_H
#define DS_CLOCK_H

#ifdef __cplusplus
extern "C" {
#endif

double ds_clock_seconds(void);

#ifdef __cplusplus
}
#endif
#endif
