#pragma once
/* The CPU-independent libm that replaces glibc's CPU-dispatched functions (portable_libm.c). */

#ifdef __cplusplus
extern "C" {
#endif

/** "SLEEF 3.5.1 purec": where this process's sin, exp, pow, ... come from. */
const char* hapsim_portable_libm(void);

#ifdef __cplusplus
}
#endif
