/* The generated functions' call paths: the timing loop, the batch loop (one thread or several), the bound-call
   trampolines and the checked call (runtime/model/cfunction.py, runtime/native/calls.py mirrors armguard_chk). */
#include "armguard.h"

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
