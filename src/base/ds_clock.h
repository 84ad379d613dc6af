/* ds_clock: wall-clock seconds from a monotonic clock, for timings and
 * progress (never for anything a result depends on). */
#ifndef DS_CLOCK_H
#define DS_CLOCK_H

#ifdef __cplusplus
extern "C" {
#endif

double ds_clock_seconds(void);
/* CPU seconds of the whole process (every thread, user and system): what
 * a stage costs on a shared machine, where wall time also counts waiting. */
double ds_clock_cpu_seconds(void);
/* CPU seconds of this process and of its ended (waited-for) children. */
double ds_clock_cpu_seconds_with_children(void);
/* CPU seconds of the calling thread. */
double ds_clock_thread_cpu_seconds(void);

#ifdef __cplusplus
}
#endif
#endif
