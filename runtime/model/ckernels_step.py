"""Hand-written C for the closed loop's fused per-sample steps, compiled into every model library after
`ckernels.py`'s and `ckernels_loop.py`'s (it calls their `armguard_faultcheck` and `armguard_band_rule`):

`armguard_monitor_residual`: the monitor's whole sample for the residual detector (`control.fused`).
`armguard_monitor_momentum`: the same for the momentum observer (`control.fused`).
`armguard_monitor_residual_x`: the residual detector's sample with the prefilter and/or the observer alongside.
`armguard_project_lower`: the projection onto the friction bounds with one active bound (`controllers.project_lower`).
`armguard_ctrl_step`: the adaptive controller's step between filtered samples (`controllers._CtrlStep`).
The Python implementations stay as the references they are tested against (tests/test_control_kernels.py,
tests/test_prediction.py).
"""

# The monitor's sample for the residual detector with the caller's reference torque, once armed (`control.fused`):
# the fault checks, the residual and its finiteness test, q_prev = q, then the threshold step, in one call.
MONITOR_STEP = r"""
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
"""

# The monitor's sample for the momentum observer, once armed (`control.fused`): the fault checks, the observer's
# terms (the generated `momentum`), its recursion, the finiteness test and the threshold step, in one call.
MONITOR_MOMENTUM = r"""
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
"""

# The residual detector's sample with the prefilter and/or De Luca's observer alongside (`control.fused`,
# FusedResidualX): Monitor.update's sequence for them, in one call.
MONITOR_X = r"""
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
"""

# `controllers.project_lower`'s common case in C: the active-set projection while at most one bound is active.
PROJECT_LOWER = r"""
typedef struct {
  int pb, max_iter;
  double* a;             /* (pb) the estimate, projected in place */
  const double* lower;   /* (pb) */
  const double* P;       /* (pb, pb) row-major, the metric's inverse */
  double* a0;            /* (pb) scratch: a on entry */
} armguard_pl;

/* Returns 1: no bound violated (a untouched); 0: done with one active bound (the caller then clips,
   np.maximum(a, lower)); 2: a second bound would become active (a restored; the caller runs the general
   Python loop). The same operations as project_lower: violations against lower - 1e-15, the largest one
   first (the first of equals), lam = (lower_k - a0_k) / P_kk (what gesv computes for 1 x 1), a = a0 + P[:, k] lam. */
int armguard_project_lower(armguard_pl* s) {
  int pb = s->pb, i, it, k = -1;
  double* a = s->a;
  const double* lo = s->lower;
  int any = 0;
  for (i = 0; i < pb; ++i) if (a[i] < lo[i]) { any = 1; break; }
  if (!any) return 1;
  for (i = 0; i < pb; ++i) s->a0[i] = a[i];
  for (it = 0; it < s->max_iter; ++it) {
    int best = -1; double gap = 0.0;
    for (i = 0; i < pb; ++i) {
      if (i == k || !(a[i] < lo[i] - 1e-15)) continue;
      double g = lo[i] - a[i];
      if (best < 0 || g > gap) { best = i; gap = g; }
    }
    if (best < 0) return 0;
    if (k >= 0) break;                      /* a second active bound: the general loop */
    k = best;
    double pkk = s->P[k * pb + k];
    if (!(pkk != 0.0)) break;
    double lam = (lo[k] - s->a0[k]) / pkk;
    for (i = 0; i < pb; ++i) a[i] = s->a0[i] + s->P[i * pb + k] * lam;
    a[k] = lo[k];
  }
  if (it >= s->max_iter && k >= 0) return 0;
  for (i = 0; i < pb; ++i) a[i] = s->a0[i];
  return 2;
}
"""

# The adaptive controller's step between two filtered samples (`controllers.AdaptiveController.step`): the
# composite rings, the fused generated step, and the estimate's update, in one call.
CTRL_STEP = r"""
typedef struct {
  int n, has_pr, ls_hold;
  armguard_fn f; const double** arg; double** res; long long* iw; double* w;   /* adaptive_step */
  const double* q;        /* (n) the step's measured q (its input buffer, loaded by the caller) */
  double* adapt;          /* (1) its adapt input */
  double* a_hat;          /* (pb) its a_hat input: the live estimate */
  double* a_next;         /* (pb) its a_next output */
  const double* tau_cmd;  /* (n) its tau_cmd output: the torque applied last period */
  double* qbuf; double* tbuf;   /* the composite filter's rings (Lq, n), (Lt, n) */
  int E, Lq, Lt, pb;
  long tick;
} armguard_ctrl;

/* Returns 1 when a filtered sample is due (the rings written and tick advanced, nothing else: the caller makes
   the sample and the rest of the step); 0 when the step is done: adapt set, the generated step run, a_next =
   a_hat when the least-squares law holds the gradient term (ls_hold and adapt), then a_hat = a_next. */
int armguard_ctrl_step(armguard_ctrl* s, int adapt) {
  int n = s->n, i;
  if (s->has_pr) {
    long tick = s->tick;
    double* qr = s->qbuf + (tick % s->Lq) * n;
    double* tr = s->tbuf + (tick % s->Lt) * n;
    for (i = 0; i < n; ++i) { qr[i] = s->q[i]; tr[i] = s->tau_cmd[i]; }
    s->tick = tick = tick + 1;
    if (!(tick % s->E || tick < s->Lq || tick < s->Lt)) return 1;
  }
  s->adapt[0] = adapt ? 1.0 : 0.0;
  s->f(s->arg, s->res, s->iw, s->w, 0);
  if (adapt && s->ls_hold) for (i = 0; i < s->pb; ++i) s->a_next[i] = s->a_hat[i];
  for (i = 0; i < s->pb; ++i) s->a_hat[i] = s->a_next[i];
  return 0;
}
"""
