/* The simulated loop's calm step in one call (runtime/simulation/calm_steps.py); runtime/native/tick.py
   mirrors armguard_tk. Needs controller.c, monitor.c, plant.c, band.c. */
#include "armguard.h"

typedef int (*armguard_monfn)(void*, double, double);
typedef struct {
  int n, pb, nd, L;            /* joints, parameters, the delay line's length (delay + 1), the sensor ring's */
  double dt;                   /* control period, s */
  armguard_sensor* sens; long sk, zi;   /* the sensors' C sample; its sample count and noise row */
  double* sens_q;              /* (n) the sensor sample's input */
  const double* dq[ARMGUARD_MAXD]; const double* dqd[ARMGUARD_MAXD]; int dhead;   /* the delay line, oldest at dhead */
  armguard_ctrl* ctrl; double* ctrl_head; int adapt;   /* the controller's C step, its 5n state block */
  armguard_monfn mon; void* mon_st; armguard_br* br;   /* the monitor's fused sample */
  double* fc_buf; int has_ref, rule_on, track_ng, gain_every, antimasking;
  long samples; double t_prev, freeze_lim;
  double* q_prev;              /* (n) the monitor's previous q (its fixed buffer) */
  unsigned char* mask; const unsigned char* held;   /* (n) the rule's mask; (N, n) the held rows or NULL */
  const double *tq, *tqd, *tqdd;     /* (N, n) the desired trajectory */
  const double *tau_a, *tau_d, *eps, *tau_cmd, *a_hat, *r, *r_mom, *ng, *thr;
  armguard_friction* fr; double* fr_in; long implicit;
  double* x;                   /* (2n) the true q | qd PyBullet returned (the caller writes it) */
  double* rec; int rec_w, has_mom, has_ng;   /* (N, rec_w) the record rows, or NULL */
  double* t_meas; unsigned char* rec_adapt;   /* (N) with rec; (N) bool, always */
  double* alog; long a_every;  /* (N / a_every + 1, pb): a_hat at the steps k % a_every == 0 */
  double* meas;                /* (2n) out: this step's measurement q | qd */
  int pending; long k_pending; int code;
} armguard_tk;

static void armguard_cpy(double* d, const double* s, int n) { for (int i = 0; i < n; ++i) d[i] = s[i]; }

/* The end of step k (after the physics step): the record row, the estimate sample, the sensors' sample. */
static void armguard_tick_end(armguard_tk* s, long k) {
  int n = s->n;
  const double* qm = s->dq[s->dhead];
  const double* qdm = s->dqd[s->dhead];
  if (s->rec) {
    double* row = s->rec + k * s->rec_w;
    const double* parts[15];
    int np = 0;
    parts[np++] = s->x; parts[np++] = s->x + n; parts[np++] = s->tq + k * n; parts[np++] = s->tau_cmd;
    parts[np++] = s->tau_d; parts[np++] = s->r; parts[np++] = s->eps; parts[np++] = qm; parts[np++] = qdm;
    parts[np++] = s->tau_a; parts[np++] = s->tqd + k * n; parts[np++] = s->tqdd + k * n;
    if (s->has_mom) parts[np++] = s->r_mom;
    if (s->has_ng) parts[np++] = s->ng;
    parts[np++] = s->thr;
    for (int j = 0; j < np; ++j) armguard_cpy(row + j * n, parts[j], n);
    s->t_meas[k] = (double)k * s->dt;
  }
  s->rec_adapt[k] = 1;
  if (s->alog && k % s->a_every == 0) armguard_cpy(s->alog + (k / s->a_every) * s->pb, s->a_hat, s->pb);
  s->sk += 1;
  long slot = s->sk % s->L;
  armguard_cpy(s->sens_q, s->x, n);
  armguard_sensor_fd(s->sens, s->zi, slot);
  s->zi += 1;
  const double* qm_new = s->sens->ring + slot * 2 * n;
  s->dq[s->dhead] = qm_new;
  s->dqd[s->dhead] = qm_new + n;
  s->dhead = (s->dhead + 1) % s->nd;
}

/* stage 0: the end of the pending step (if any), then step k; stage 1: step k after the controller (the caller
   finished its filtered sample); stage 3: step k from the monitor's kernel on (the caller made the noise-gain
   update and put its scale in the rule's buffer); stage 2: the end of the pending step only.
   Returns 0: step k is ready for the physics step (the friction's torques in fr->out); 1: the same, and the
   velocity motors' forces changed (fr->motor_cur); 3: the controller's filtered sample is due (its rings
   advanced; call stage 1 after it); 5: the monitor's noise-gain update is due (the measurement is in s->meas;
   call stage 3 after it); 4: step k ran the controller and the monitor, whose code is in s->code, and is not
   calm from there (the caller finishes it). */
int armguard_tick(armguard_tk* s, long k, int stage) {
  int n = s->n;
  if (s->pending) { armguard_tick_end(s, s->k_pending); s->pending = 0; }
  if (stage == 2) return 0;
  const double* qm = s->dq[s->dhead];
  const double* qdm = s->dqd[s->dhead];
  const double* qdes = s->tq + k * n;
  const double* qddes = s->tqd + k * n;
  if (stage == 0) {
    armguard_cpy(s->meas, qm, n); armguard_cpy(s->meas + n, qdm, n);
    double* h = s->ctrl_head;
    armguard_cpy(h, qm, n); armguard_cpy(h + n, qdm, n); armguard_cpy(h + 2 * n, qdes, n);
    armguard_cpy(h + 3 * n, qddes, n); armguard_cpy(h + 4 * n, s->tqdd + k * n, n);
    if (armguard_ctrl_step(s->ctrl, s->adapt)) return 3;
  }
  if (stage <= 1 && s->track_ng && s->samples % s->gain_every == 0) return 5;
  double t = (double)k * s->dt;
  double* b = s->fc_buf;
  int pb = s->pb;
  armguard_cpy(b, qm, n); armguard_cpy(b + n, qdm, n); armguard_cpy(b + 2 * n, s->tau_a, n);
  armguard_cpy(b + 3 * n, s->a_hat, pb); armguard_cpy(b + 3 * n + pb, qdes, n);
  armguard_cpy(b + 4 * n + pb, qddes, n); armguard_cpy(b + 5 * n + pb, s->q_prev, n);
  if (s->has_ref) armguard_cpy(b + 6 * n + pb, s->tau_d, n);
  for (int i = 0; i < n; ++i) s->mask[i] = s->held ? s->held[k * n + i] : 0;
  int code = s->mon(s->mon_st, t, t - s->t_prev);
  s->code = code;
  if (code || s->br->suspicious || (s->antimasking && (s->br->detected || t <= s->freeze_lim))) return 4;
  armguard_cpy(s->fr_in, s->tau_cmd, n);
  armguard_cpy(s->fr_in + n, s->x + n, n);
  int rc = armguard_friction_cmd(s->fr);
  if (rc == 4) return 4;
  s->samples += 1;
  s->t_prev = t;
  if (rc & 1) s->implicit += 1;
  s->pending = 1;
  s->k_pending = k;
  return (rc & 2) ? 1 : 0;
}
