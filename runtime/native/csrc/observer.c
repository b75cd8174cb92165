/* De Luca's momentum observer (control.detectors.MomentumObserver) and the replay's kernel over N samples
   (runtime/native/observer.py). Needs rule.c. */
#include "armguard.h"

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
   n <= ARMGUARD_MAXN. Returns N, or (check != 0) k < N when r is non-finite at sample k: r_out row k and the observer's state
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
      double m = armguard_rule_hold(n, rk, mu, thr, h, held, NULL, NULL);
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
