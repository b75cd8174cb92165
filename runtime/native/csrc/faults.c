/* One sample's fault checks (control.faultcheck.FaultCheck); runtime/native/faults.py mirrors armguard_fc. */
#include "armguard.h"

/* One sample's fault checks (faultcheck.FaultCheck: _stateless, _consistency, then _stuck), the same
   comparisons on the same floating-point values. buf: q, qd, tau (n each), a_hat (pb), then with has_des
   q_des, qd_des, q_prev (n each; q_prev valid when has_prev). Returns 0, or kind * 1024 + joint (1023: no
   joint); kinds 1 timestamp, 2 nonfinite_q, 3 nonfinite_qd, 4 nonfinite_tau, 5 nonfinite_estimate,
   6 position_limit, 7 velocity_limit, 8 nonfinite_desired, 9 consistency, 10 stuck, 11 tracking. */
typedef struct {
  int n, pb;
  double* buf;
  const double* mid;     /* (2n): the centre of the (q, qd) box */
  const double* half;    /* (2n): its half-widths */
  double* acc;           /* (n): q_anchor + sum qd dt */
  double anchor;
  int anchored;
  double window, cmax;
  double* changed_at;    /* (n): stamp of each reading's last change */
  double* qdes_at;       /* (n): the desired position then */
  double stuck_lim;      /* stuck_s - TOL */
  double stuck_travel, tracking_max;   /* tracking_max: INFINITY when off */
  double* cand_at;       /* (n): stamp since which a joint's other stuck conditions hold (INFINITY: not now) */
  const int* fc_idx;     /* (n): index of Fc_i in a_hat */
  double stuck_torque;   /* x Fc^: the torque beyond gravity friction can hold on a still joint */
  double hold_lim;       /* stuck_hold_s - TOL */
  armguard_fn g; const double** g_arg; double** g_res; long long* g_iw; double* g_w;   /* G(q, a_b) */
  double* g_q; double* g_a; const double* g_out;   /* its input buffers (n, pb) and output (n) */
} armguard_fc;

int armguard_faultcheck(armguard_fc* s, double t, double dt, int has_des, int has_prev) {
  int n = s->n, i;
  const double* b = s->buf;
  if (!(dt > 0.0)) return 1 * 1024 + 1023;
  for (int g = 0; g < 3; ++g)
    for (i = 0; i < n; ++i)
      if (!isfinite(b[g * n + i])) return (2 + g) * 1024 + i;
  for (i = 0; i < s->pb; ++i)
    if (!isfinite(b[3 * n + i])) return 5 * 1024 + 1023;
  double zmax = 0.0; int jmax = -1;
  for (i = 0; i < 2 * n; ++i) {
    double z = fabs(b[i] - s->mid[i]) - s->half[i];
    if (jmax < 0 || z > zmax) { zmax = z; jmax = i; }
  }
  if (zmax > 0.0) return (jmax < n ? 6 : 7) * 1024 + jmax % n;
  const double* qdes = b + 3 * n + s->pb;
  if (has_des)
    for (i = 0; i < n; ++i)
      if (!isfinite(qdes[i]) || !isfinite(qdes[n + i])) return 8 * 1024 + i;
  double* acc = s->acc;
  if (!s->anchored) {
    for (i = 0; i < n; ++i) acc[i] = b[i];
    s->anchor = t;
    s->anchored = 1;
  } else {           /* every sample is checked; the one closing a window re-anchors after its check */
    double emax = 0.0; int emj = -1;
    for (i = 0; i < n; ++i) {
      double step = b[n + i] * dt;
      acc[i] = acc[i] + step;
      double e = fabs(b[i] - acc[i]);
      if (emj < 0 || e > emax) { emax = e; emj = i; }
    }
    if (emax > s->cmax) return 9 * 1024 + emj;
    if (t - s->anchor >= s->window) {
      for (i = 0; i < n; ++i) acc[i] = b[i];
      s->anchor = t;
    }
  }
  if (!has_des) return 0;
  if (!has_prev) {
    for (i = 0; i < n; ++i) { s->changed_at[i] = t; s->qdes_at[i] = qdes[i]; s->cand_at[i] = INFINITY; }
    return 0;
  }
  const double* qp = qdes + 2 * n;
  int any_same = 0;
  for (i = 0; i < n; ++i) {
    if (b[i] == qp[i]) any_same = 1;
    else { s->changed_at[i] = t; s->qdes_at[i] = qdes[i]; }
  }
  if (any_same) {  /* frozen, the desired position moved on and is away from it, the velocity derived from q */
    int g_done = 0;
    for (i = 0; i < n; ++i) {
      if (!(b[i] == qp[i] && t - s->changed_at[i] >= s->stuck_lim && fabs(qdes[i] - s->qdes_at[i]) > s->stuck_travel
            && fabs(qdes[i] - b[i]) > s->stuck_travel && b[n + i] == 0.0)) {
        s->cand_at[i] = INFINITY;
        continue;
      }
      if (s->cand_at[i] == INFINITY) s->cand_at[i] = t;
      if (t - s->cand_at[i] >= s->hold_lim) return 10 * 1024 + i;
      /* ... and the torque beyond gravity is more than static friction holds */
      if (!s->g) continue;
      if (!g_done) {
        int k;
        for (k = 0; k < n; ++k) s->g_q[k] = b[k];
        for (k = 0; k < s->pb; ++k) s->g_a[k] = b[3 * n + k];
        s->g(s->g_arg, s->g_res, s->g_iw, s->g_w, 0);
        g_done = 1;
      }
      double fc = b[3 * n + s->fc_idx[i]];
      if (!(fc > 0.0)) fc = 0.0;
      if (fabs(b[2 * n + i] - s->g_out[i]) > s->stuck_torque * fc) return 10 * 1024 + i;
    }
  } else {
    for (i = 0; i < n; ++i) s->cand_at[i] = INFINITY;
  }
  double emax = 0.0; int emj = -1;
  for (i = 0; i < n; ++i) {
    double e = fabs(b[i] - qdes[i]);
    if (emj < 0 || e > emax) { emax = e; emj = i; }
  }
  if (emax > s->tracking_max) return 11 * 1024 + emj;
  return 0;
}
