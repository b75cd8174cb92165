/* The threshold rule's persistence step (control.detectors.ThresholdRule._update_timed), the one C form of it:
   the monitor's band rule (band.c) and the replay's momentum kernel (observer.c) both call it. */
#include "armguard.h"

/* Per joint i of n: over_i = dev_i > thr_i; held_i = held_i + dt while over, else 0 (s, the time over the
   threshold). over may be NULL. Returns max_i held_i (the rule holds when it reaches the persistence). dev, thr:
   the deviation |r - mu| and this step's threshold, computed by the caller (a band, a scale or a per-joint term
   goes into thr there). */
static double armguard_rule_hold(int n, const double* dev, const double* thr, double dt, double* held,
                                 unsigned char* over) {
  double hmax = 0.0;
  for (int i = 0; i < n; ++i) {
    int ov = dev[i] > thr[i];
    if (over) over[i] = (unsigned char)ov;
    held[i] = ov ? held[i] + dt : 0.0;
    if (i == 0 || held[i] > hmax) hmax = held[i];
  }
  return hmax;
}
