/* The monitor's threshold step (control.detectors.reversal_band + ThresholdRule._update_timed, the noise-model
   scale and the suspicion band) in one call; runtime/native/band.py mirrors armguard_br. Needs rule.c. The
   Python pair stays the reference (to round-off: exp is libm's here and numpy's there). */
#include "armguard.h"

typedef struct {
  int n, has_band, has_scale, has_suspect;
  const double *mu, *thr0, *suspect0;   /* (n): mu, k sigma, k_suspect sigma */
  const double *a_hat; const long long* fc_idx;   /* Fc^_i = |a_hat[fc_idx[i]]| */
  double v_w, stick, v_stick, w_stick, margin, pers, suspect_s, tol;
  double *held, *held_s;                /* (n) state: time over threshold, over the suspicion band */
  double *dev, *thr;                    /* (n) out: |r - mu|, this step's threshold */
  unsigned char* over;                  /* (n) out */
  double hmax; int detected, suspicious;
} armguard_br;

/* n <= ARMGUARD_MAXN (BandRuleC checks). r, qd_des, qd_meas (n): this sample; held_mask (n) 0/1 (joints held still: no band); scale (n) or unused.
   Returns 1 when the rule holds (hmax >= pers (1 - tol)), else 0; detected latches. */
int armguard_band_rule(armguard_br* s, const double* r, const double* qd_des, const double* qd_meas,
                       const unsigned char* held_mask, const double* scale, double dt) {
  int n = s->n, i;
  double sthr[ARMGUARD_MAXN];           /* the suspicion band's threshold */
  for (i = 0; i < n; ++i) {             /* this step's deviation and threshold per joint */
    double band = 0.0;
    if (s->has_band) {
      double fc = fabs(s->a_hat[s->fc_idx[i]]);
      double x = qd_des[i] / s->v_w;
      band = 2.0 * fc * exp(-(x * x));
      if (s->stick > 0.0) {
        double a = qd_meas[i] / s->w_stick, b = qd_des[i] / s->v_stick;
        band = band + s->stick * fc * exp(-(a * a) - b * b);
      }
      if (s->margin > 0.0) band = band + s->margin * fc;
      if (held_mask[i]) band = 0.0;
    }
    double sc = s->has_scale ? scale[i] : 1.0;
    s->thr[i] = s->thr0[i] * sc + band;
    if (s->has_suspect) sthr[i] = s->suspect0[i] * sc + band;
  }
  s->hmax = armguard_rule_hold(n, r, s->mu, s->thr, dt, s->held, s->dev, s->over);
  if (s->has_suspect)
    s->suspicious = armguard_rule_hold(n, r, s->mu, sthr, dt, s->held_s, NULL, NULL) >= s->suspect_s * (1 - s->tol);
  int act = s->hmax >= s->pers * (1 - s->tol);
  if (act) s->detected = 1;
  return act;
}
