"""Hand-written C for the simulated plant's per-step numerics, compiled into every model library beside the
generated code (stdlib only), and used by `sim.plant.Plant` / `sim.sensors.Sensors` when they are handed a
model library (`Plant.use_kernels`; `simulation.loop.simulate` does).

`armguard_sensor_fd`: one fault-free encoder sample with a finite-difference velocity (`Sensors.sample`'s
numpy fast path): q_meas = step * rint((q + q_noise z) / step), qd_meas = (q_meas - q_prev) / dt.
`armguard_friction_cmd`: the torque a substep applies, tau - (Fv qd + Fc tanh(qd / v_eps)) (`Plant.step`'s
explicit smooth friction), with a slow joint's Coulomb part on its velocity motor (the stiff treatment; the
caller sets the motors when their forces change), or the word that the implicit viscous path is needed.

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
  const unsigned char* viscous_stiff;   /* (n) */
  const double* in;      /* (2n): tau | qd (the caller writes them) */
  double* out;           /* (n): tau - friction */
  double* motor;         /* (n) out: the velocity motors' forces (the Coulomb level of each slow joint, else 0) */
  double* motor_cur;     /* (n): the motors' forces now; set to motor when they change */
} armguard_friction;

/* One substep's explicit friction (Plant._friction_torque without Stribeck). A joint slower than
   v_implicit (when stiff_possible) is "slow": its Coulomb part goes to its velocity motor and only Fv qd is
   applied. Returns bit 0: some joint is slow; bit 1: the motors' forces changed (motor_cur = motor now: the
   caller sets the motors); 4 alone: a slow joint is viscously stiff (the caller takes its implicit path;
   out, motor and motor_cur untouched). */
int armguard_friction_cmd(armguard_friction* s) {
  int n = s->n, i, rc = 0;
  const double* tau = s->in;
  const double* qd = s->in + n;
  if (s->stiff_possible)
    for (i = 0; i < n; ++i)
      if (fabs(qd[i]) < s->v_implicit[i]) {
        if (s->viscous_stiff[i]) return 4;
        rc = 1;
      }
  for (i = 0; i < n; ++i) {
    double x = qd[i];
    int slow = rc && fabs(x) < s->v_implicit[i];
    double f = slow ? s->fv[i] * x : s->fv[i] * x + s->fc[i] * tanh(x * s->inv_eps);
    s->out[i] = tau[i] - f;
    s->motor[i] = slow ? s->fc[i] : 0.0;
  }
  if (s->stiff_possible) {
    for (i = 0; i < n; ++i)
      if (s->motor[i] != s->motor_cur[i]) rc |= 2;
    if (rc & 2)
      for (i = 0; i < n; ++i) s->motor_cur[i] = s->motor[i];
  }
  return rc;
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
                ("fv", _D), ("fc", _D), ("v_implicit", _D), ("viscous_stiff", _D), ("in_", _D), ("out", _D),
                ("motor", _D), ("motor_cur", _D)]
