/* The adaptive controller's C step (controllers.AdaptiveController.step between filtered samples) and the
   projection onto the friction bounds with one active bound (controllers.project_lower);
   runtime/native/controller.py mirrors armguard_pl and armguard_ctrl. */
#include "armguard.h"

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
