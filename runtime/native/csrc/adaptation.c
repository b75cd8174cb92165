/* Composite adaptation's hot path (control.composite): one filtered sample (FilteredPrediction.update, in
   two calls around the batched regressor) and one recursive least-squares step (CompositeLS.update).
   runtime/native/adaptation.py mirrors armguard_cp. The Python stays the reference (the filter to round-off:
   tanh is libm's here and numpy's there; the RLS solves with partial-pivoting elimination, numpy with LAPACK). */
#include "armguard.h"

typedef struct {
  int n, pb, E, m, Lq, Lt;
  double h, dt, alpha, cv, v_stick;
  const long long* fv;   /* (n): the column of Fv_i */
  const long long* fc;   /* (n): the column of Fc_i */
  const double* qbuf;    /* (Lq, n) ring of measured positions */
  const double* tbuf;    /* (Lt, n) ring of applied torques */
  double* Q; double* QD; double* QDD;   /* (7, n): the regressor plan's inputs */
  const double* R;       /* (7, pb, n): its outputs, column-major per state */
  double *p1, *w2, *n1, *n2, *t1, *t2, *s1, *s2, *W;   /* (n, pb) or (n,) row-major */
  unsigned char* valid;  /* (n) */
  double *tau, *vs, *Yp, *Yn;   /* scratch (n), (n), (n, pb), (n, pb) */
  int first;
} armguard_cp;

/* The seven regressor states of the sample made at `tick` (the count after this period's write). */
void armguard_cp_prepare(armguard_cp* s, long tick) {
  int n = s->n, E = s->E, m = s->m, Lq = s->Lq, Lt = s->Lt, i, j;
  const double* qb = s->qbuf;
  const double* tb = s->tbuf;
  for (i = 0; i < n; ++i) {
    double acc = tb[((tick - Lt) % Lt) * n + i];
    for (j = 1; j < E; ++j) acc = acc + tb[((tick - Lt + j) % Lt) * n + i];
    s->tau[i] = acc / (double)E;
  }
  const double* qc = qb + ((tick - 1 - m) % Lq) * n;
  const double* qc0 = qb + ((tick - Lq + m) % Lq) * n;
  const double* qa = qb + ((tick - 1) % Lq) * n;
  const double* qz = qb + (tick % Lq) * n;
  double wide = (double)(E + 2 * m) * s->dt / (double)E;
  for (i = 0; i < n; ++i) {
    double qm = 0.5 * (qc[i] + qc0[i]);
    double v = (qc[i] - qc0[i]) / s->dt;
    double dq = s->h * v;
    s->vs[i] = (qa[i] - qz[i]) / wide;
    for (j = 0; j < 7; ++j) s->Q[j * n + i] = qm;
    /* the momentum at the segment's end q_c, velocity centred there (control.composite's docstring) */
    s->Q[0 * n + i] = qc[i]; s->Q[1 * n + i] = qc[i];
    s->Q[2 * n + i] = qm + dq; s->Q[3 * n + i] = qm + dq;
    s->Q[4 * n + i] = qm - dq; s->Q[5 * n + i] = qm - dq;
    s->QDD[0 * n + i] = (qa[i] - qb[((tick - 1 - 2 * m) % Lq) * n + i]) / (2.0 * m * s->dt / (double)E);
    s->QDD[2 * n + i] = v; s->QDD[4 * n + i] = v;
    s->QD[6 * n + i] = v;
  }
}

/* The filters' update from the regressor outputs R (after armguard_cp_prepare and the plan's run). */
void armguard_cp_filter(armguard_cp* s) {
  int n = s->n, pb = s->pb, i, j;
  const double* R = s->R;
  long st = (long)pb * n;
  double h2 = 2.0 * s->h, a = s->alpha, ad = a / s->dt;
  for (i = 0; i < n; ++i)
    for (j = 0; j < pb; ++j) {
      long c = (long)j * n + i;
      double hv = ((R[2 * st + c] - R[3 * st + c]) - (R[4 * st + c] - R[5 * st + c])) / h2;
      s->Yp[i * pb + j] = R[c] - R[st + c];
      s->Yn[i * pb + j] = R[6 * st + c] - hv;
    }
  for (i = 0; i < n; ++i) {
    s->Yn[i * pb + s->fv[i]] = s->vs[i];
    s->Yn[i * pb + s->fc[i]] = tanh(s->vs[i] / s->cv);
  }
  long np_ = (long)n * pb, k;
  if (s->first) {
    memcpy(s->p1, s->Yp, np_ * sizeof(double));
    memcpy(s->n1, s->Yn, np_ * sizeof(double));
    memcpy(s->n2, s->Yn, np_ * sizeof(double));
    memcpy(s->t1, s->tau, n * sizeof(double));
    memcpy(s->t2, s->tau, n * sizeof(double));
    memset(s->w2, 0, np_ * sizeof(double));
    s->first = 0;
  }
  for (k = 0; k < np_; ++k) {
    double d1 = ad * (s->Yp[k] - s->p1[k]);
    s->p1[k] = s->p1[k] + a * (s->Yp[k] - s->p1[k]);
    s->w2[k] = s->w2[k] + a * (d1 - s->w2[k]);
    s->n1[k] = s->n1[k] + a * (s->Yn[k] - s->n1[k]);
    s->n2[k] = s->n2[k] + a * (s->n1[k] - s->n2[k]);
    s->W[k] = s->w2[k] + s->n2[k];
  }
  for (i = 0; i < n; ++i) {
    s->t1[i] = s->t1[i] + a * (s->tau[i] - s->t1[i]);
    s->t2[i] = s->t2[i] + a * (s->t1[i] - s->t2[i]);
    double low = fabs(s->vs[i]) < s->v_stick ? 1.0 : 0.0;
    s->s1[i] = s->s1[i] + a * (low - s->s1[i]);
    s->s2[i] = s->s2[i] + a * (s->s1[i] - s->s2[i]);
    s->valid[i] = s->s2[i] < 0.01;
  }
}

/* One RLS step on the whitened rows of (W (n, pb), e (n,)) with valid[i] != 0 (CompositeLS.update):
   S = I + Wt P Wt^T, G = P Wt^T S^-1, P -= G Wt P (symmetrised), optional forgetting (grow = 1 + beta dt > 1)
   bounded by P(0)'s diagonal p0d; corr (pb,) = G (w e). P (pb, pb) row-major, updated in place.
   work: >= 3 n pb + n n + n doubles. Returns 0, or 1 when the step is skipped (no valid row, a singular S,
   a non-finite gain): corr = 0 and P unchanged. */
int armguard_rls(int n, int pb, const double* W, const double* e, const double* w, const unsigned char* valid,
                 double* P, double grow, const double* p0d, double* corr, double* work) {
  int r[64], m = 0, a, b, i, j, k;
  for (i = 0; i < n && i < 64; ++i) if (valid[i]) r[m++] = i;
  memset(corr, 0, pb * sizeof(double));
  if (m == 0) return 1;
  double* Wt = work;             /* (m, pb) whitened rows */
  double* WP = Wt + m * pb;      /* (m, pb) Wt P */
  double* X = WP + m * pb;       /* (m, pb) S^-1 WP = G^T */
  double* S = X + m * pb;        /* (m, m) */
  double* ee = S + m * m;        /* (m) */
  for (a = 0; a < m; ++a)
    for (j = 0; j < pb; ++j) Wt[a * pb + j] = W[r[a] * pb + j] * w[r[a]];
  for (a = 0; a < m; ++a) {
    double* wp = WP + a * pb;
    for (j = 0; j < pb; ++j) wp[j] = 0.0;
    for (k = 0; k < pb; ++k) {
      double x = Wt[a * pb + k];
      const double* pk = P + k * pb;
      for (j = 0; j < pb; ++j) wp[j] += x * pk[j];
    }
  }
  for (a = 0; a < m; ++a)
    for (b = 0; b < m; ++b) {
      double acc = 0.0;
      for (j = 0; j < pb; ++j) acc += WP[a * pb + j] * Wt[b * pb + j];
      S[a * m + b] = acc + (a == b ? 1.0 : 0.0);
    }
  memcpy(X, WP, (size_t)m * pb * sizeof(double));
  for (k = 0; k < m; ++k) {          /* Gaussian elimination with partial pivoting on S X = WP */
    int piv = k;
    for (a = k + 1; a < m; ++a) if (fabs(S[a * m + k]) > fabs(S[piv * m + k])) piv = a;
    if (!(fabs(S[piv * m + k]) > 0.0)) return 1;
    if (piv != k) {
      for (b = 0; b < m; ++b) { double t = S[k * m + b]; S[k * m + b] = S[piv * m + b]; S[piv * m + b] = t; }
      for (j = 0; j < pb; ++j) { double t = X[k * pb + j]; X[k * pb + j] = X[piv * pb + j]; X[piv * pb + j] = t; }
    }
    for (a = k + 1; a < m; ++a) {
      double f = S[a * m + k] / S[k * m + k];
      if (f == 0.0) continue;
      for (b = k; b < m; ++b) S[a * m + b] -= f * S[k * m + b];
      for (j = 0; j < pb; ++j) X[a * pb + j] -= f * X[k * pb + j];
    }
  }
  for (k = m - 1; k >= 0; --k)
    for (j = 0; j < pb; ++j) {
      double acc = X[k * pb + j];
      for (b = k + 1; b < m; ++b) acc -= S[k * m + b] * X[b * pb + j];
      X[k * pb + j] = acc / S[k * m + k];
    }
  double tot = 0.0;
  for (k = 0; k < m * pb; ++k) tot += X[k];
  if (!isfinite(tot)) return 1;
  for (i = 0; i < pb; ++i)           /* P -= G WP, G = X^T */
    for (a = 0; a < m; ++a) {
      double x = X[a * pb + i];
      const double* wp = WP + a * pb;
      double* pi = P + i * pb;
      for (j = 0; j < pb; ++j) pi[j] -= x * wp[j];
    }
  for (i = 0; i < pb; ++i)           /* symmetrise: (P + P^T) / 2 */
    for (j = i + 1; j < pb; ++j) {
      double v = (P[i * pb + j] + P[j * pb + i]) * 0.5;
      P[i * pb + j] = v; P[j * pb + i] = v;
    }
  for (a = 0; a < m; ++a) ee[a] = e[r[a]] * w[r[a]];
  if (grow > 1.0) {
    for (k = 0; k < pb * pb; ++k) P[k] *= grow;
    int any = 0;
    for (i = 0; i < pb; ++i) if (P[i * pb + i] > p0d[i]) any = 1;
    if (any) {
      double* sc = Wt;                 /* reuse (m pb >= pb) */
      for (i = 0; i < pb; ++i) sc[i] = P[i * pb + i] > p0d[i] ? sqrt(p0d[i] / P[i * pb + i]) : 1.0;
      for (i = 0; i < pb; ++i)
        for (j = 0; j < pb; ++j) P[i * pb + j] *= sc[i] * sc[j];
    }
  }
  for (i = 0; i < pb; ++i) {
    double acc = 0.0;
    for (a = 0; a < m; ++a) acc += X[a * pb + i] * ee[a];
    corr[i] = acc;
  }
  return 0;
}
