/* ds_constants: the mathematical constants and unit conversions every layer
 * shares, defined once.  A conversion is named for its direction:
 * X_PER_Y multiplies a value in Y to give it in X. */
#ifndef DS_CONSTANTS_H
#define DS_CONSTANTS_H

#define DS_PI 3.14159265358979323846
#define DS_TWO_PI 6.28318530717958647692

/* rotary speed: rev/min <-> rad/s */
#define DS_RPM_PER_RAD_S (60.0 / DS_TWO_PI)
#define DS_RAD_S_PER_RPM (DS_TWO_PI / 60.0)

/* rate of penetration: ft/hr <-> m/s */
#define DS_M_PER_FT 0.3048
#define DS_M_S_PER_FT_HR (DS_M_PER_FT / 3600.0)
#define DS_FT_HR_PER_M_S (3600.0 / DS_M_PER_FT)

#endif
