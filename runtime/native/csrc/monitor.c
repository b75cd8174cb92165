/* The monitor's fused samples (control.native_monitor): the residual detector's, the momentum observer's,
   and the residual detector's with the prefilter and/or the observer alongside. runtime/native/monitor.py
   mirrors armguard_mon, armguard_monm, armguard_ma, armguard_monx. Needs faults.c, band.c, observer.c. */
#include "armguard.h"

typedef struct {
  armguard_fc* fc;       /* fc->buf: q | qd | tau | a_hat | q_des | qd_des | q_prev | tau_ref */
  armguard_br* br;
  double* r;             /* (n) out: tau - tau_ref */
  double* q_prev;        /* (n) the monitor's previous q, set to q */
  const unsigned char* held;   /* (n) */
  const double* scale;   /* (n), read when br->has_scale */
  int rule_on;           /* 0: detector "none" (no threshold step) */
} armguard_mon;

/* Both monitor steps' end: the residual r (n) with sum (its entries summed in order) -> -(1 + j) when it is
   non-finite (first joint j), else the threshold step on b's qd_des and qd (when rule_on): 65536 if it holds,
   else 0. */
static int armguard_mon_finish(armguard_br* br, const double* r, double sum, const double* b, int n, int pb,
                               int rule_on, const unsigned char* held, const double* scale, double dt) {
  int i;
  if (!isfinite(sum)) {
    for (i = 0; i < n; ++i)
      if (!isfinite(r[i])) return -(1 + i);
    return -1;
  }
  if (!rule_on) return 0;
  return armguard_band_rule(br, r, b + 4 * n + pb, b + n, held, scale, dt) ? 65536 : 0;
}

/* The residual kernels' start: the fault checks, then r = tau - tau_ref and q_prev = q. Returns the checks'
   code (0: passed). */
static int armguard_res_start(armguard_mon* m, double t, double dt) {
  armguard_fc* fc = m->fc;
  int n = fc->n, pb = fc->pb, i;
  int code = armguard_faultcheck(fc, t, dt, 1, 1);
  if (code) return code;
  const double* b = fc->buf;
  const double* tau = b + 2 * n;
  const double* tref = b + 6 * n + pb;
  for (i = 0; i < n; ++i) {
    m->r[i] = tau[i] - tref[i];
    m->q_prev[i] = b[i];
  }
  return 0;
}

/* Returns a fault code of armguard_faultcheck (1..12287), -(1 + j) for a non-finite residual (first joint j),
   65536 when the rule holds, else 0. The finiteness test sums r in order, as numpy's reduce does for n < 8. */
int armguard_monitor_residual(armguard_mon* m, double t, double dt) {
  armguard_fc* fc = m->fc;
  int n = fc->n, i;
  int code = armguard_res_start(m, t, dt);
  if (code) return code;
  double sum = 0.0;
  for (i = 0; i < n; ++i) sum = sum + m->r[i];
  return armguard_mon_finish(m->br, m->r, sum, fc->buf, n, fc->pb, m->rule_on, m->held, m->scale, dt);
}

typedef struct {
  armguard_fc* fc;       /* fc->buf: q | qd | tau | a_hat | q_des | qd_des | q_prev */
  armguard_br* br;
  armguard_fn f; const double** arg; double** res; long long* iw; double* w;   /* momentum(q, qd, a_b) */
  double* f_in;          /* (2n + pb) its input block: q | qd | a_b */
  const double* a_obs;   /* (pb) the observer's estimate */
  const double* p; const double* beta;   /* (n) its outputs */
  const double* p0; const double* K;     /* (n) */
  double* integral;      /* (n) state */
  double* r;             /* (n) the residual (state: the recursion reads the previous r) */
  double* q_prev;        /* (n) the monitor's previous q, set to q */
  const unsigned char* held;
  const double* scale;
  int pb;
} armguard_monm;

/* One observer step on the sample buffer b (q | qd | tau ...): the terms momentum(q, qd, a_obs) into p, beta,
   then MomentumObserver.update's recursion (and armguard_momentum_rule's), operation for operation:
   I += ((tau - beta) + r) dt; r = ((p - p0) - I) K. */
static void armguard_obs_step(const double* b, int n, int pb, double dt, armguard_fn f, const double** arg,
                              double** res, long long* iw, double* w, double* f_in, const double* a_obs,
                              const double* p, const double* beta, const double* p0, const double* K,
                              double* integral, double* r) {
  int i;
  for (i = 0; i < n; ++i) { f_in[i] = b[i]; f_in[n + i] = b[n + i]; }
  for (i = 0; i < pb; ++i) f_in[2 * n + i] = a_obs[i];
  f(arg, res, iw, w, 0);
  armguard_obs_recursion(n, b + 2 * n, beta, p, p0, K, dt, integral, r);
}

/* Returns as armguard_monitor_residual: a fault code, -(1 + j) for a non-finite residual, 65536 when the rule
   holds, else 0. */
int armguard_monitor_momentum(armguard_monm* m, double t, double dt) {
  armguard_fc* fc = m->fc;
  int n = fc->n, pb = m->pb, i;
  int code = armguard_faultcheck(fc, t, dt, 1, 1);
  if (code) return code;
  const double* b = fc->buf;
  for (i = 0; i < n; ++i) m->q_prev[i] = b[i];
  armguard_obs_step(b, n, pb, dt, m->f, m->arg, m->res, m->iw, m->w, m->f_in, m->a_obs, m->p, m->beta, m->p0,
                    m->K, m->integral, m->r);
  double sum = 0.0;
  for (i = 0; i < n; ++i) sum = sum + m->r[i];
  return armguard_mon_finish(m->br, m->r, sum, b, n, pb, 1, m->held, m->scale, dt);
}

typedef struct { int m; long k; double* ring; double* sum; double* out; } armguard_ma;

/* detectors.MovingAverage.update on x (n): the ring row k % m, the running sum (recomputed from the ring, row
   by row in order, every m samples: numpy's axis-0 reduce for n >= 2), out = sum / min(k + 1, m). */
static void armguard_ma_update(armguard_ma* a, const double* x, int n) {
  long k = a->k;
  int m = a->m, i = (int)(k % m), j, r;
  double* row = a->ring + (long)i * n;
  if (i == m - 1) {
    for (j = 0; j < n; ++j) row[j] = x[j];
    for (j = 0; j < n; ++j) {
      double s = a->ring[j];
      for (r = 1; r < m; ++r) s = s + a->ring[(long)r * n + j];
      a->sum[j] = s;
    }
  } else {
    for (j = 0; j < n; ++j) a->sum[j] = a->sum[j] - row[j];
    for (j = 0; j < n; ++j) row[j] = x[j];
    for (j = 0; j < n; ++j) a->sum[j] = a->sum[j] + row[j];
  }
  a->k = k + 1;
  double d = (double)(k + 1 < m ? k + 1 : m);
  for (j = 0; j < n; ++j) a->out[j] = a->sum[j] / d;
}

typedef struct {
  armguard_mon base;     /* as armguard_monitor_residual; base.r: the raw residual tau - tau_ref */
  armguard_ma* pre;      /* the residual's prefilter (NULL: none); the rule sees pre->out */
  armguard_fn f; const double** arg; double** res; long long* iw; double* w;   /* the observer (f NULL: none) */
  double* f_in; const double* a_obs; const double* p; const double* beta; const double* p0; const double* K;
  double* integral; double* r_mom;
  armguard_ma* pre_mom;  /* the observer residual's prefilter (NULL: none) */
} armguard_monx;

/* Returns as armguard_monitor_residual. The order is Monitor.update's: the checks, r = tau - tau_ref (q_prev =
   q), the prefilter, the observer alongside (its terms, its recursion, its prefilter), then the finiteness
   test and the threshold step on the prefiltered residual. */
int armguard_monitor_residual_x(armguard_monx* m, double t, double dt) {
  armguard_mon* mb = &m->base;
  armguard_fc* fc = mb->fc;
  int n = fc->n, pb = fc->pb, i;
  int code = armguard_res_start(mb, t, dt);
  if (code) return code;
  const double* b = fc->buf;
  const double* r = mb->r;
  if (m->pre) { armguard_ma_update(m->pre, mb->r, n); r = m->pre->out; }
  if (m->f) {
    armguard_obs_step(b, n, pb, dt, m->f, m->arg, m->res, m->iw, m->w, m->f_in, m->a_obs, m->p, m->beta, m->p0,
                      m->K, m->integral, m->r_mom);
    if (m->pre_mom) armguard_ma_update(m->pre_mom, m->r_mom, n);
  }
  double sum = 0.0;
  for (i = 0; i < n; ++i) sum = sum + r[i];
  return armguard_mon_finish(mb->br, r, sum, b, n, pb, mb->rule_on, mb->held, mb->scale, dt);
}
