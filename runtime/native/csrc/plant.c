/* The simulated plant's per-step numerics (sim.plant.Plant, sim.sensors.Sensors); runtime/native/plant.py
   mirrors armguard_sensor and armguard_friction. Every floating-point operation is the Python's, in the same
   order: bit-identical to the numpy / math paths (tanh is libm's on both sides). */
#include "armguard.h"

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
