"""Hand-written C compiled into every model library beside the generated code (stdlib only).

`BENCH_SHIM`: the timing loop (`armguard_time_ns`), the batch loop (`armguard_batch`) and the bound-call
trampolines (`armguard_bind`, `armguard_call<k>`, 64 slots) the ctypes layer (`cfunction`) calls through.

`armguard_faultcheck`: one sample's fault checks (`control.faultcheck.FaultCheck`: stateless checks and the
consistency integral) in one call, the monitor's hot path; the Python implementation stays as the
reference it is tested against.

`armguard_momentum_rule`: De Luca's momentum observer (`detectors.MomentumObserver.update`) and the
time-based threshold rule (`detectors.ThresholdRule._update_timed` with no band, no scaling and no
suspicion band) over N samples in one C loop: the replay's fast path (`runtime.logs.fastreplay`). Every
floating-point operation is the Python's, in the same order (compiled with -ffp-contract=off: no fused
multiply-add), so the results are bit-identical to the streaming Monitor (tested).
"""

# A tight timing loop in C, compiled into every library: raw cost of one generated call.
BENCH_SHIM = r"""
#include <time.h>
typedef int (*armguard_fn)(const double**, double**, long long*, double*, int);
double armguard_time_ns(armguard_fn f, const double** arg, double** res, long long* iw, double* w,
                        long iters) {
  struct timespec a, b;
  clock_gettime(CLOCK_MONOTONIC, &a);
  for (long i = 0; i < iters; ++i) f(arg, res, iw, w, 0);
  clock_gettime(CLOCK_MONOTONIC, &b);
  return ((double)(b.tv_sec - a.tv_sec) * 1e9 + (double)(b.tv_nsec - a.tv_nsec)) / (double)iters;
}
/* Batch: N calls in one C loop. Input i of call k is in_base[i] + k in_step[i] (step 0: the same input for
   every call), output j is out_base[j] + k out_step[j]; arg/res are the function's own pointer arrays
   (sizes sz_arg, sz_res). Returns 0, or 1 + the index of the first call that failed. */
long armguard_batch(armguard_fn f, int n_in, int n_out, const double** in_base, const long long* in_step,
                    double** out_base, const long long* out_step, const double** arg, double** res,
                    long long* iw, double* w, long n) {
  for (long k = 0; k < n; ++k) {
    for (int i = 0; i < n_in; ++i) arg[i] = in_base[i] + k * in_step[i];
    for (int j = 0; j < n_out; ++j) res[j] = out_base[j] + k * out_step[j];
    if (f(arg, res, iw, w, 0)) return k + 1;
  }
  return 0;
}
/* The batch on several threads: the N states in `threads` contiguous chunks, each with its own pointer and
   work arrays (sizes from the function's _work), the first chunk on the calling thread. Every state is the
   same call on the same inputs as in armguard_batch, so the outputs are the same bit for bit. Returns 0,
   1 + the index of the first state that failed (the states after it may be written), or -1 when the work
   arrays cannot be allocated (nothing called). A thread that cannot be started runs its chunk here. */
#include <pthread.h>
#include <stdlib.h>
typedef struct {
  armguard_fn f; int n_in, n_out; const double** in_base; const long long* in_step; double** out_base;
  const long long* out_step; const double** arg; double** res; long long* iw; double* w; long k0, k1, fail;
} armguard_chunk;
static void* armguard_chunk_run(void* p) {
  armguard_chunk* c = (armguard_chunk*)p;
  c->fail = armguard_batch(c->f, c->n_in, c->n_out, c->in_base, c->in_step, c->out_base, c->out_step, c->arg,
                           c->res, c->iw, c->w, c->k1 - c->k0);
  if (c->fail) c->fail += c->k0;
  return NULL;
}
#define ARMGUARD_MAX_THREADS 64
long armguard_batch_threads(armguard_fn f, int n_in, int n_out, const double** in_base, const long long* in_step,
                            double** out_base, const long long* out_step, long long sz_arg, long long sz_res,
                            long long sz_iw, long long sz_w, long n, int threads) {
  if (threads > ARMGUARD_MAX_THREADS) threads = ARMGUARD_MAX_THREADS;
  if (threads > n) threads = (int)n;
  if (threads < 1) threads = 1;
  armguard_chunk c[ARMGUARD_MAX_THREADS];
  pthread_t tid[ARMGUARD_MAX_THREADS];
  int started[ARMGUARD_MAX_THREADS];
  /* per thread: its input pointers (n_in), shifted by k0 states, then arg, res, iw, w */
  long long per = n_in + n_out + sz_arg + sz_res + sz_iw + sz_w;
  char* mem = (char*)calloc((size_t)threads, (size_t)per * 8);
  if (!mem) return -1;
  for (int t = 0; t < threads; ++t) {
    long k0 = n * t / threads, k1 = n * (t + 1) / threads;
    char* m = mem + (size_t)t * (size_t)per * 8;
    const double** ib = (const double**)m;
    double** ob = (double**)(m + 8 * n_in);
    for (int i = 0; i < n_in; ++i) ib[i] = in_base[i] + k0 * in_step[i];
    for (int j = 0; j < n_out; ++j) ob[j] = out_base[j] + k0 * out_step[j];
    armguard_chunk ch = {f, n_in, n_out, ib, in_step, ob, out_step,
                         (const double**)(m + 8 * (n_in + n_out)), (double**)(m + 8 * (n_in + n_out + sz_arg)),
                         (long long*)(m + 8 * (n_in + n_out + sz_arg + sz_res)),
                         (double*)(m + 8 * (n_in + n_out + sz_arg + sz_res + sz_iw)), k0, k1, 0};
    c[t] = ch;
  }
  for (int t = 1; t < threads; ++t) started[t] = pthread_create(&tid[t], NULL, armguard_chunk_run, &c[t]) == 0;
  armguard_chunk_run(&c[0]);
  for (int t = 1; t < threads; ++t) {
    if (started[t]) pthread_join(tid[t], NULL);
    else armguard_chunk_run(&c[t]);
  }
  long fail = 0;
  for (int t = 0; t < threads && !fail; ++t) fail = c[t].fail;
  free(mem);
  return fail;
}
/* Bound calls: ctypes calls a no-argument trampoline ~4x faster than the 5-argument CasADi entry. */
typedef struct { armguard_fn f; const double** arg; double** res; long long* iw; double* w; } armguard_slot;
#define ARMGUARD_SLOTS 64
static armguard_slot armguard_slots[ARMGUARD_SLOTS];
int armguard_bind(int k, armguard_fn f, const double** arg, double** res, long long* iw, double* w) {
  if (k < 0 || k >= ARMGUARD_SLOTS) return -1;
  armguard_slot s = {f, arg, res, iw, w};
  armguard_slots[k] = s;
  return 0;
}
#define ARMGUARD_TRAMPOLINE(k) int armguard_call##k(void) { armguard_slot* s = &armguard_slots[k]; \
  return s->f(s->arg, s->res, s->iw, s->w, 0); }
ARMGUARD_TRAMPOLINE(0) ARMGUARD_TRAMPOLINE(1) ARMGUARD_TRAMPOLINE(2) ARMGUARD_TRAMPOLINE(3)
ARMGUARD_TRAMPOLINE(4) ARMGUARD_TRAMPOLINE(5) ARMGUARD_TRAMPOLINE(6) ARMGUARD_TRAMPOLINE(7)
ARMGUARD_TRAMPOLINE(8) ARMGUARD_TRAMPOLINE(9) ARMGUARD_TRAMPOLINE(10) ARMGUARD_TRAMPOLINE(11)
ARMGUARD_TRAMPOLINE(12) ARMGUARD_TRAMPOLINE(13) ARMGUARD_TRAMPOLINE(14) ARMGUARD_TRAMPOLINE(15)
ARMGUARD_TRAMPOLINE(16) ARMGUARD_TRAMPOLINE(17) ARMGUARD_TRAMPOLINE(18) ARMGUARD_TRAMPOLINE(19)
ARMGUARD_TRAMPOLINE(20) ARMGUARD_TRAMPOLINE(21) ARMGUARD_TRAMPOLINE(22) ARMGUARD_TRAMPOLINE(23)
ARMGUARD_TRAMPOLINE(24) ARMGUARD_TRAMPOLINE(25) ARMGUARD_TRAMPOLINE(26) ARMGUARD_TRAMPOLINE(27)
ARMGUARD_TRAMPOLINE(28) ARMGUARD_TRAMPOLINE(29) ARMGUARD_TRAMPOLINE(30) ARMGUARD_TRAMPOLINE(31)
ARMGUARD_TRAMPOLINE(32) ARMGUARD_TRAMPOLINE(33) ARMGUARD_TRAMPOLINE(34) ARMGUARD_TRAMPOLINE(35)
ARMGUARD_TRAMPOLINE(36) ARMGUARD_TRAMPOLINE(37) ARMGUARD_TRAMPOLINE(38) ARMGUARD_TRAMPOLINE(39)
ARMGUARD_TRAMPOLINE(40) ARMGUARD_TRAMPOLINE(41) ARMGUARD_TRAMPOLINE(42) ARMGUARD_TRAMPOLINE(43)
ARMGUARD_TRAMPOLINE(44) ARMGUARD_TRAMPOLINE(45) ARMGUARD_TRAMPOLINE(46) ARMGUARD_TRAMPOLINE(47)
ARMGUARD_TRAMPOLINE(48) ARMGUARD_TRAMPOLINE(49) ARMGUARD_TRAMPOLINE(50) ARMGUARD_TRAMPOLINE(51)
ARMGUARD_TRAMPOLINE(52) ARMGUARD_TRAMPOLINE(53) ARMGUARD_TRAMPOLINE(54) ARMGUARD_TRAMPOLINE(55)
ARMGUARD_TRAMPOLINE(56) ARMGUARD_TRAMPOLINE(57) ARMGUARD_TRAMPOLINE(58) ARMGUARD_TRAMPOLINE(59)
ARMGUARD_TRAMPOLINE(60) ARMGUARD_TRAMPOLINE(61) ARMGUARD_TRAMPOLINE(62) ARMGUARD_TRAMPOLINE(63)
/* The checked call's test and call in one (`CFunction.__call__`): the input block's strict entries [0, n_strict)
   must be finite and the bound entries [n_strict, n_all) (a_min, tau_max: +-inf means no bound) not NaN, tested on
   the IEEE bits (whatever the math flags); then the call, and the output copied row-major into `rows` (one
   matrix output of r x c; NULL: none). Returns -1 on a bad input (Python names it), else the function's status. */
#include <stdint.h>
#include <string.h>
typedef struct {
  armguard_fn f; const double** arg; double** res; long long* iw; double* w;
  const double* block; long n_strict, n_all; const double* out; double* rows; long r, c;
} armguard_chk;
int armguard_checked(const armguard_chk* s) {
  const uint64_t E = 0x7ff0000000000000ULL, M = 0x000fffffffffffffULL;
  uint64_t u;
  for (long i = 0; i < s->n_strict; ++i) {
    memcpy(&u, s->block + i, 8);
    if ((u & E) == E) return -1;
  }
  for (long i = s->n_strict; i < s->n_all; ++i) {
    memcpy(&u, s->block + i, 8);
    if ((u & E) == E && (u & M)) return -1;
  }
  int rc = s->f(s->arg, s->res, s->iw, s->w, 0);
  if (rc == 0 && s->rows)
    for (long i = 0; i < s->r; ++i)
      for (long j = 0; j < s->c; ++j) s->rows[i * s->c + j] = s->out[j * s->r + i];
  return rc;
}
/* armguard_checked in a call slot's shape (armguard_bind's f, with the armguard_chk struct as `arg`): the checked
   call through a no-argument trampoline. */
int armguard_checked_slot(const double** arg, double** res, long long* iw, double* w, int mem) {
  (void)res; (void)iw; (void)w; (void)mem;
  return armguard_checked((const armguard_chk*)(const void*)arg);
}
"""


MOMENTUM_RULE = r"""
#include <math.h>
/* De Luca's observer recursion on one sample (MomentumObserver.update's operations, in order; every observer
   kernel calls this): I += ((tau - beta) + r) dt; r = ((p - p0) - I) K, all (n). */
static void armguard_obs_recursion(int n, const double* tau, const double* beta, const double* p,
                                   const double* p0, const double* K, double dt, double* integral, double* r) {
  for (int i = 0; i < n; ++i) {
    double tmp = tau[i] - beta[i];
    tmp = tmp + r[i];
    tmp = tmp * dt;
    integral[i] = integral[i] + tmp;
    double ri = p[i] - p0[i];
    ri = ri - integral[i];
    ri = ri * K[i];
    r[i] = ri;
  }
}

/* N samples of n joints; arrays (N, n) row-major unless noted.
   dt (N,) s; tau, p, beta (N, n); K, mu, thr (n,); armed (N,) 0/1; pers = persistence_s (1 - tol).
   State in/out: p0 (n,) (valid when *have_p0), integral (n,), r (n,), held (n,), *hmax, *detected.
   Out: r_out (N, n), active (N,) 0/1, joints (n,) 0/1 at the detecting sample, *k_detect (-1: none).
   Returns N, or (check != 0) k < N when r is non-finite at sample k: r_out row k and the observer's state
   then hold sample k's values (as the streaming observer's do) and the caller faults there. */
long armguard_momentum_rule(long N, int n, const double* dt, const double* tau, const double* p,
                            const double* beta, const double* K, const double* mu, const double* thr,
                            const unsigned char* armed, double pers, double* p0, int* have_p0,
                            double* integral, double* r, double* held, double* hmax, int* detected,
                            double* r_out, unsigned char* active, unsigned char* joints, long* k_detect,
                            int check) {
  for (long k = 0; k < N; ++k) {
    const double* pk = p + k * n;
    const double* bk = beta + k * n;
    const double* tk = tau + k * n;
    double* rk = r_out + k * n;
    double h = dt[k];
    if (!*have_p0) {
      for (int i = 0; i < n; ++i) p0[i] = pk[i];
      *have_p0 = 1;
    }
    int finite = 1;
    armguard_obs_recursion(n, tk, bk, pk, p0, K, h, integral, r);
    for (int i = 0; i < n; ++i) {
      rk[i] = r[i];
      if (!isfinite(r[i])) finite = 0;
    }
    if (!finite && check) return k;
    active[k] = 0;
    if (armed[k]) {
      double m = 0.0;
      int first = 1;
      for (int i = 0; i < n; ++i) {
        double dev = fabs(rk[i] - mu[i]);
        double hi = held[i] + h;
        hi = hi * (dev > thr[i] ? 1.0 : 0.0);
        held[i] = hi;
        if (first || hi > m) m = hi;
        first = 0;
      }
      *hmax = m;
      active[k] = m >= pers;
      if (!*detected && m >= pers) {
        *detected = 1;
        *k_detect = k;
        for (int i = 0; i < n; ++i) joints[i] = held[i] >= pers;
      }
    }
  }
  return N;
}
"""

FAULTCHECK = r"""
#include <math.h>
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
"""
