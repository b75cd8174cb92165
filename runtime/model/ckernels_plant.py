"""Hand-written C for the simulated plant's per-step numerics, compiled into every model library beside the
generated code (stdlib only), and used by `sim.plant.Plant` / `sim.sensors.Sensors` when they are handed a
model library (`Plant.use_kernels`; `simulation.loop.simulate` does).

`armguard_sensor_fd`: one fault-free encoder sample with a finite-difference velocity (`Sensors.sample`'s
numpy fast path): q_meas = step * rint((q + q_noise z) / step), qd_meas = (q_meas - q_prev) / dt.
`armguard_friction_cmd`: the torque a substep applies, tau - (Fv qd + Fc tanh(qd / v_eps)) (`Plant.step`'s
explicit smooth friction), and whether a joint is slow enough for the implicit (stiff) treatment.

Every floating-point operation is the Python's, in the same order, compiled without fused multiply-add
(`cflags.shim_opts`, never FMA): the results are bit-identical to the numpy / math paths, which stay as the references
they are tested against (tests/test_plant_kernels.py). tanh is libm's on both sides (math.tanh calls it).
"""

import ctypes

PLANT = r"""
#include <math.h>
typedef struct {
  int n, has_noise, has_step;
  double q_noise, step, dt;
  const double* q;       /* (n): this period's true q (the caller writes it) */
  const double* z;       /* (rows, n): the standard normals of the sensor's stream */
  double* q_prev;        /* (n) state: the previous q_meas */
  double* ring;          /* (L, 2n): samples q_meas | qd_meas */
} armguard_sensor;

/* Sample into ring row `slot`, with the noise of row `zi` of z. */
void armguard_sensor_fd(armguard_sensor* s, long zi, long slot) {
  int n = s->n, i;
  const double* z = s->z + zi * n;
  double* qm = s->ring + slot * 2 * n;
  double* qdm = qm + n;
  for (i = 0; i < n; ++i) {
    double x = s->q[i];
    if (s->has_noise) x = x + s->q_noise * z[i];
    if (s->has_step) {
      x = x / s->step;
      x = rint(x);
      x = s->step * x;
    }
    qm[i] = x;
    qdm[i] = (x - s->q_prev[i]) / s->dt;
    s->q_prev[i] = x;
  }
}

typedef struct {
  int n, stiff_possible;
  double inv_eps;
  const double *fv, *fc, *v_implicit;   /* (n) */
  const double* in;      /* (2n): tau | qd (the caller writes them) */
  double* out;           /* (n): tau - friction */
} armguard_friction;

/* Returns 1 (out then unspecified) when some |qd_i| < v_implicit_i: the caller takes the implicit path. */
int armguard_friction_cmd(armguard_friction* s) {
  int n = s->n, i;
  const double* tau = s->in;
  const double* qd = s->in + n;
  if (s->stiff_possible)
    for (i = 0; i < n; ++i)
      if (fabs(qd[i]) < s->v_implicit[i]) return 1;
  for (i = 0; i < n; ++i) {
    double x = qd[i];
    double f = s->fv[i] * x + s->fc[i] * tanh(x * s->inv_eps);
    s->out[i] = tau[i] - f;
  }
  return 0;
}
"""

# the structs below mirror the C above (kept beside it, so the layouts stay one)

_D = ctypes.c_void_p


class SensorStruct(ctypes.Structure):
    """`armguard_sensor` (pointers as addresses)."""

    _fields_ = [("n", ctypes.c_int), ("has_noise", ctypes.c_int), ("has_step", ctypes.c_int),
                ("q_noise", ctypes.c_double), ("step", ctypes.c_double), ("dt", ctypes.c_double),
                ("q", _D), ("z", _D), ("q_prev", _D), ("ring", _D)]


class FrictionStruct(ctypes.Structure):
    """`armguard_friction` (pointers as addresses)."""

    _fields_ = [("n", ctypes.c_int), ("stiff_possible", ctypes.c_int), ("inv_eps", ctypes.c_double),
                ("fv", _D), ("fc", _D), ("v_implicit", _D), ("in_", _D), ("out", _D)]
