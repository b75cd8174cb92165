/* armguard's hand-written C: the shared declarations of every file in this folder.

   The files are compiled as one translation unit, `unity.c` (the order there: a file may use what the files
   before it define; the static helpers are inlined across files as they would be in one file). The build
   (runtime/model/compile.py) writes this header and the .c files into its build folder and compiles unity.c
   with the shim's flags (runtime/model/cflags.py SHIM_OPT: -O2, no fused multiply-add, so the kernels do the
   Python references' floating-point operations in the same order). Every struct the Python side mirrors with
   ctypes is listed in layout.c (its size and every field's offset and size), which the loader compares with
   the mirrors (runtime/native/layout.py). */
#ifndef ARMGUARD_H
#define ARMGUARD_H
#include <time.h>
#include <pthread.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <stddef.h>

/* A CasADi generated function: f(arg, res, iw, w, mem) -> status (0: success). */
typedef int (*armguard_fn)(const double**, double**, long long*, double*, int);

#define ARMGUARD_MAXN 64   /* joints a kernel's stack scratch holds (the RLS's row list too) */
#define ARMGUARD_MAXD 16   /* the sensor delay line's longest length in the tick */

#endif
