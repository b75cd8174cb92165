/* The threshold rule's persistence step (control.detectors.ThresholdRule._compare + _update_timed), the one C
   form of it: the monitor's band rule (band.c) and the replay's momentum kernel (observer.c) both call it. */
#include "armguard.h"

/* Per joint i of n: dev_i = |r_i - mu_i|, over_i = dev_i > thr_i, held_i = (held_i + dt) over_i (s, the time
   over the threshold; ThresholdRule's `held += dt; held *= over`). Returns max_i held_i (the rule holds when it
   reaches the persistence). thr: this step's threshold, computed by the caller (a band, a scale or a per-joint
   term goes into thr there). dev and over (outputs) may be NULL.
   The deviation is computed here, in the one loop, not by the caller into a scratch array: the replay kernel
   calls this on every sample of n ~ 7 joints, where the caller's separate loop made the kernel 1.25x slower
   at the shim's -O3 (38.1 against 30.5 ns per sample, the Panda; `studies/replay_kernel_timing.py`). */
static double armguard_rule_hold(int n, const double* r, const double* mu, const double* thr, double dt,
                                 double* held, double* dev, unsigned char* over) {
  double hmax = 0.0;
  for (int i = 0; i < n; ++i) {
    double d = fabs(r[i] - mu[i]);
    int ov = d > thr[i];
    if (dev) dev[i] = d;
    if (over) over[i] = (unsigned char)ov;
    double hi = (held[i] + dt) * (ov ? 1.0 : 0.0);
    held[i] = hi;
    if (i == 0 || hi > hmax) hmax = hi;
  }
  return hmax;
}
