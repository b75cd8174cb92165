/* armguard generated model for robot 'planar2' (n = 2) -- DO NOT EDIT.
 * Made by `armguard derive planar2` (make derive) from planar2.toml.
 * input hash (sha256 of spec + derivation source): 8225429d2c817df8988b146c838ab05609e45929f2c571210a14ea038c096f02
 * spec sha256: 7b9694fa46c94faf2f0fe111ca1f29cfcc282a15b853f2a911570f08ece95fab
 * Convention: CasADi calling convention, f(const double** arg, double** res, long long* iw,
 * double* w, int mem); matrices dense column-major; units SI (rad, rad/s, N m).
 * Argument order:
 *   regressor(q[2x1], qd[2x1], qdd[2x1]) -> (Y[2x10])
 *   regressor_sl(q[2x1], qd[2x1], qr_d[2x1], qr_dd[2x1]) -> (Y[2x10])
 *   H(q[2x1], a_b[10x1]) -> (H[2x2])
 *   C(q[2x1], qd[2x1], a_b[10x1]) -> (C[2x2])
 *   G(q[2x1], a_b[10x1]) -> (G[2x1])
 *   inverse_dynamics(q[2x1], qd[2x1], qdd[2x1], a_b[10x1]) -> (tau[2x1])
 *   adaptive_step(q[2x1], qd[2x1], q_des[2x1], qd_des[2x1], qdd_des[2x1], a_hat[10x1], lam[2x1], kd[2x1], gamma_inv[10x1], dt[1x1], adapt[1x1], a_min[10x1], tau_max[2x1]) -> (tau_a[2x1], tau_d[2x1], s[2x1], a_next[10x1], eps[2x1], tau_cmd[2x1])
 *   pdff_step(q[2x1], qd[2x1], q_des[2x1], qd_des[2x1], qdd_des[2x1], a_bar[10x1], kp[2x1], kd[2x1]) -> (tau_a[2x1], tau_d[2x1])
 *   momentum(q[2x1], qd[2x1], a_b[10x1]) -> (p[2x1], beta[2x1])
 */
/* How to prefix internal symbols */
#ifdef CASADI_CODEGEN_PREFIX
  #define CASADI_NAMESPACE_CONCAT(NS, ID) _CASADI_NAMESPACE_CONCAT(NS, ID)
  #define _CASADI_NAMESPACE_CONCAT(NS, ID) NS ## ID
  #define CASADI_PREFIX(ID) CASADI_NAMESPACE_CONCAT(CODEGEN_PREFIX, ID)
#else
  #define CASADI_PREFIX(ID) model_ ## ID
#endif

#include <math.h>

#ifndef casadi_real
#define casadi_real double
#endif

#ifndef casadi_int
#define casadi_int long long int
#endif

/* Add prefix to internal symbols */
#define casadi_f0 CASADI_PREFIX(f0)
#define casadi_f1 CASADI_PREFIX(f1)
#define casadi_f2 CASADI_PREFIX(f2)
#define casadi_f3 CASADI_PREFIX(f3)
#define casadi_f4 CASADI_PREFIX(f4)
#define casadi_f5 CASADI_PREFIX(f5)
#define casadi_f6 CASADI_PREFIX(f6)
#define casadi_f7 CASADI_PREFIX(f7)
#define casadi_f8 CASADI_PREFIX(f8)
#define casadi_fabs CASADI_PREFIX(fabs)
#define casadi_s0 CASADI_PREFIX(s0)
#define casadi_s1 CASADI_PREFIX(s1)
#define casadi_s2 CASADI_PREFIX(s2)
#define casadi_s3 CASADI_PREFIX(s3)
#define casadi_s4 CASADI_PREFIX(s4)
#define casadi_sq CASADI_PREFIX(sq)

/* Symbol visibility in DLLs */
#ifndef CASADI_SYMBOL_EXPORT
  #if defined(_WIN32) || defined(__WIN32__) || defined(__CYGWIN__)
    #if defined(STATIC_LINKED)
      #define CASADI_SYMBOL_EXPORT
    #else
      #define CASADI_SYMBOL_EXPORT __declspec(dllexport)
    #endif
  #elif defined(__GNUC__) && defined(GCC_HASCLASSVISIBILITY)
    #define CASADI_SYMBOL_EXPORT __attribute__ ((visibility ("default")))
  #else
    #define CASADI_SYMBOL_EXPORT
  #endif
#endif

casadi_real casadi_sq(casadi_real x) { return x*x;}

casadi_real casadi_fabs(casadi_real x) {
/* Pre-c99 compatibility */
#if __STDC_VERSION__ < 199901L
  return x>0 ? x : -x;
#else
  return fabs(x);
#endif
}

#ifndef casadi_inf
  #define casadi_inf INFINITY
#endif

#ifndef casadi_nan
  #define casadi_nan NAN
#endif

/* Configuration this file was compiled with */
CASADI_SYMBOL_EXPORT void model_casadi_version(int* major, int* minor, int* patch) {
  *major = 3;
  *minor = 8;
  *patch = 2;
}
CASADI_SYMBOL_EXPORT int model_casadi_int_size(void) { return (int) sizeof(casadi_int); }
CASADI_SYMBOL_EXPORT int model_casadi_real_size(void) { return (int) sizeof(casadi_real); }

static const casadi_int casadi_s0[3] = {2, 1, 1};
static const casadi_int casadi_s1[3] = {2, 10, 1};
static const casadi_int casadi_s2[3] = {10, 1, 1};
static const casadi_int casadi_s3[3] = {2, 2, 1};
static const casadi_int casadi_s4[3] = {1, 1, 1};

/* regressor:(q[2],qd[2],qdd[2])->(Y[2x10]) */
static int casadi_f0(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14, a15, a16, a17;
  a00=arg[2]? arg[2][0] : 0;
  a01=9.8100000000000005e+00;
  a02=arg[0]? arg[0][0] : 0;
  a03=cos(a02);
  a03=(a01*a03);
  a03=(a00+a03);
  a04=(a00+a03);
  if (res[0]!=0) res[0][0]=a04;
  a04=0.;
  if (res[0]!=0) res[0][1]=a04;
  a05=arg[1]? arg[1][0] : 0;
  a06=casadi_sq(a05);
  a02=sin(a02);
  a01=(a01*a02);
  a02=(a06-a01);
  a02=(a02-a06);
  if (res[0]!=0) res[0][2]=a02;
  if (res[0]!=0) res[0][3]=a04;
  if (res[0]!=0) res[0][4]=a00;
  if (res[0]!=0) res[0][5]=a04;
  if (res[0]!=0) res[0][6]=a05;
  if (res[0]!=0) res[0][7]=a04;
  a02=100.;
  a06=(a02*a05);
  a06=tanh(a06);
  if (res[0]!=0) res[0][8]=a06;
  if (res[0]!=0) res[0][9]=a04;
  a06=arg[0]? arg[0][1] : 0;
  a07=cos(a06);
  a08=8.0000000000000004e-01;
  a09=(a08*a00);
  a09=(a09*a07);
  a03=(a03+a09);
  a09=(a07*a03);
  a10=-8.0000000000000004e-01;
  a11=(a10*a00);
  a06=sin(a06);
  a11=(a11*a06);
  a01=(a01+a11);
  a11=(a01*a06);
  a09=(a09-a11);
  a11=arg[2]? arg[2][1] : 0;
  a12=(a08*a11);
  a09=(a09+a12);
  a12=arg[1]? arg[1][1] : 0;
  a13=(a10*a05);
  a13=(a13*a06);
  a14=(a07*a13);
  a15=(a08*a05);
  a15=(a15*a07);
  a15=(a05+a15);
  a16=(a15*a06);
  a14=(a14+a16);
  a16=(a12*a14);
  a09=(a09-a16);
  a05=(a05+a12);
  a14=(a14*a05);
  a09=(a09+a14);
  a00=(a00+a11);
  a11=1.;
  a14=(a08*a07);
  a11=(a11+a14);
  a14=(a07*a11);
  a10=(a10*a06);
  a16=(a06*a10);
  a14=(a14-a16);
  a16=(a00*a14);
  a16=(a09+a16);
  a17=casadi_sq(a05);
  a10=(a07*a10);
  a11=(a06*a11);
  a10=(a10+a11);
  a11=(a17*a10);
  a16=(a16-a11);
  if (res[0]!=0) res[0][10]=a16;
  a16=(a08*a00);
  a09=(a09+a16);
  if (res[0]!=0) res[0][11]=a09;
  a15=(a07*a15);
  a13=(a13*a06);
  a15=(a15-a13);
  a13=(a08*a12);
  a15=(a15+a13);
  a09=(a05*a15);
  a07=(a07*a01);
  a03=(a03*a06);
  a07=(a07+a03);
  a15=(a12*a15);
  a05=(a05*a13);
  a15=(a15-a05);
  a07=(a07+a15);
  a09=(a09-a07);
  a14=(a17*a14);
  a14=(a09-a14);
  a10=(a00*a10);
  a14=(a14-a10);
  if (res[0]!=0) res[0][12]=a14;
  a08=(a08*a17);
  a09=(a09-a08);
  if (res[0]!=0) res[0][13]=a09;
  if (res[0]!=0) res[0][14]=a00;
  if (res[0]!=0) res[0][15]=a00;
  if (res[0]!=0) res[0][16]=a04;
  if (res[0]!=0) res[0][17]=a12;
  if (res[0]!=0) res[0][18]=a04;
  a02=(a02*a12);
  a02=tanh(a02);
  if (res[0]!=0) res[0][19]=a02;
  return 0;
}

CASADI_SYMBOL_EXPORT int regressor(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f0(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int regressor_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void regressor_release(int mem) {
}

CASADI_SYMBOL_EXPORT void regressor_incref(void) {
}

CASADI_SYMBOL_EXPORT void regressor_decref(void) {
}

CASADI_SYMBOL_EXPORT casadi_int regressor_n_in(void) { return 3;}

CASADI_SYMBOL_EXPORT casadi_int regressor_n_out(void) { return 1;}

CASADI_SYMBOL_EXPORT casadi_real regressor_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* regressor_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "qdd";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* regressor_name_out(casadi_int i) {
  switch (i) {
    case 0: return "Y";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* regressor_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    case 2: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* regressor_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s1;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int regressor_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 3;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int regressor_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 3*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* regressor_sl:(q[2],qd[2],qr_d[2],qr_dd[2])->(Y[2x10]) */
static int casadi_f1(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  casadi_real a24;
  a00=arg[3]? arg[3][0] : 0;
  a01=9.8100000000000005e+00;
  a02=arg[0]? arg[0][0] : 0;
  a03=cos(a02);
  a03=(a01*a03);
  a03=(a00+a03);
  a04=(a00+a03);
  if (res[0]!=0) res[0][0]=a04;
  a04=0.;
  if (res[0]!=0) res[0][1]=a04;
  a05=arg[1]? arg[1][0] : 0;
  a06=arg[2]? arg[2][0] : 0;
  a07=(a05*a06);
  a02=sin(a02);
  a01=(a01*a02);
  a02=(a07-a01);
  a02=(a02-a07);
  if (res[0]!=0) res[0][2]=a02;
  if (res[0]!=0) res[0][3]=a04;
  if (res[0]!=0) res[0][4]=a00;
  if (res[0]!=0) res[0][5]=a04;
  if (res[0]!=0) res[0][6]=a06;
  if (res[0]!=0) res[0][7]=a04;
  a02=100.;
  a07=(a02*a06);
  a07=tanh(a07);
  if (res[0]!=0) res[0][8]=a07;
  if (res[0]!=0) res[0][9]=a04;
  a07=arg[0]? arg[0][1] : 0;
  a08=cos(a07);
  a09=8.0000000000000004e-01;
  a10=(a09*a00);
  a10=(a10*a08);
  a03=(a03+a10);
  a10=(a08*a03);
  a07=sin(a07);
  a11=-8.0000000000000004e-01;
  a12=(a11*a00);
  a12=(a12*a07);
  a01=(a01+a12);
  a12=(a07*a01);
  a10=(a10-a12);
  a12=arg[3]? arg[3][1] : 0;
  a13=(a09*a12);
  a10=(a10+a13);
  a13=arg[2]? arg[2][1] : 0;
  a14=(a11*a05);
  a14=(a14*a07);
  a15=(a08*a14);
  a16=(a09*a05);
  a16=(a16*a08);
  a16=(a05+a16);
  a17=(a16*a07);
  a15=(a15+a17);
  a17=(a13*a15);
  a10=(a10-a17);
  a17=-5.0000000000000000e-01;
  a18=arg[1]? arg[1][1] : 0;
  a05=(a05+a18);
  a19=(a11*a06);
  a19=(a19*a07);
  a20=(a08*a19);
  a21=(a09*a06);
  a21=(a21*a08);
  a21=(a06+a21);
  a22=(a07*a21);
  a20=(a20+a22);
  a20=(a05*a20);
  a06=(a06+a13);
  a15=(a15*a06);
  a22=(a20-a15);
  a22=(a17*a22);
  a10=(a10+a22);
  a22=5.0000000000000000e-01;
  a20=(a22*a20);
  a10=(a10+a20);
  a15=(a22*a15);
  a10=(a10+a15);
  a15=(a05*a06);
  a11=(a11*a07);
  a20=(a08*a11);
  a23=1.;
  a24=(a09*a08);
  a23=(a23+a24);
  a24=(a07*a23);
  a20=(a20+a24);
  a24=(a15*a20);
  a24=(a10-a24);
  a23=(a08*a23);
  a11=(a07*a11);
  a23=(a23-a11);
  a00=(a00+a12);
  a12=(a23*a00);
  a24=(a24+a12);
  if (res[0]!=0) res[0][10]=a24;
  a24=(a09*a00);
  a10=(a10+a24);
  if (res[0]!=0) res[0][11]=a10;
  a21=(a08*a21);
  a19=(a07*a19);
  a21=(a21-a19);
  a19=(a09*a13);
  a21=(a21+a19);
  a21=(a05*a21);
  a10=(a22*a21);
  a16=(a08*a16);
  a14=(a14*a07);
  a16=(a16-a14);
  a18=(a09*a18);
  a16=(a16+a18);
  a06=(a16*a06);
  a22=(a22*a06);
  a10=(a10+a22);
  a08=(a08*a01);
  a07=(a07*a03);
  a08=(a08+a07);
  a16=(a13*a16);
  a05=(a05*a19);
  a16=(a16-a05);
  a08=(a08+a16);
  a06=(a06-a21);
  a17=(a17*a06);
  a08=(a08+a17);
  a10=(a10-a08);
  a23=(a15*a23);
  a23=(a10-a23);
  a20=(a20*a00);
  a23=(a23-a20);
  if (res[0]!=0) res[0][12]=a23;
  a09=(a09*a15);
  a10=(a10-a09);
  if (res[0]!=0) res[0][13]=a10;
  if (res[0]!=0) res[0][14]=a00;
  if (res[0]!=0) res[0][15]=a00;
  if (res[0]!=0) res[0][16]=a04;
  if (res[0]!=0) res[0][17]=a13;
  if (res[0]!=0) res[0][18]=a04;
  a02=(a02*a13);
  a02=tanh(a02);
  if (res[0]!=0) res[0][19]=a02;
  return 0;
}

CASADI_SYMBOL_EXPORT int regressor_sl(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f1(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int regressor_sl_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void regressor_sl_release(int mem) {
}

CASADI_SYMBOL_EXPORT void regressor_sl_incref(void) {
}

CASADI_SYMBOL_EXPORT void regressor_sl_decref(void) {
}

CASADI_SYMBOL_EXPORT casadi_int regressor_sl_n_in(void) { return 4;}

CASADI_SYMBOL_EXPORT casadi_int regressor_sl_n_out(void) { return 1;}

CASADI_SYMBOL_EXPORT casadi_real regressor_sl_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* regressor_sl_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "qr_d";
    case 3: return "qr_dd";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* regressor_sl_name_out(casadi_int i) {
  switch (i) {
    case 0: return "Y";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* regressor_sl_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    case 2: return casadi_s0;
    case 3: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* regressor_sl_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s1;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int regressor_sl_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 4;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int regressor_sl_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 4*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* H:(q[2],a_b[10])->(H[2x2]) */
static int casadi_f2(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a0, a1, a2, a3, a4, a5, a6, a7, a8;
  a0=arg[1]? arg[1][0] : 0;
  a0=(2.*a0);
  a1=arg[1]? arg[1][2] : 0;
  a0=(a0+a1);
  a1=arg[0]? arg[0][1] : 0;
  a2=cos(a1);
  a3=1.;
  a4=8.0000000000000004e-01;
  a5=(a4*a2);
  a3=(a3+a5);
  a5=(a2*a3);
  a1=sin(a1);
  a6=-8.0000000000000004e-01;
  a6=(a6*a1);
  a7=(a1*a6);
  a5=(a5-a7);
  a7=(2.*a5);
  a8=arg[1]? arg[1][5] : 0;
  a7=(a7*a8);
  a0=(a0+a7);
  a7=-2.;
  a2=(a2*a6);
  a1=(a1*a3);
  a2=(a2+a1);
  a7=(a7*a2);
  a1=arg[1]? arg[1][6] : 0;
  a7=(a7*a1);
  a0=(a0+a7);
  a7=arg[1]? arg[1][7] : 0;
  a0=(a0+a7);
  if (res[0]!=0) res[0][0]=a0;
  a4=(a4+a5);
  a4=(a4*a8);
  a2=(a2*a1);
  a4=(a4-a2);
  a4=(a4+a7);
  if (res[0]!=0) res[0][1]=a4;
  if (res[0]!=0) res[0][2]=a4;
  a4=1.6000000000000001e+00;
  a4=(a4*a8);
  a4=(a4+a7);
  if (res[0]!=0) res[0][3]=a4;
  return 0;
}

CASADI_SYMBOL_EXPORT int H(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f2(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int H_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void H_release(int mem) {
}

CASADI_SYMBOL_EXPORT void H_incref(void) {
}

CASADI_SYMBOL_EXPORT void H_decref(void) {
}

CASADI_SYMBOL_EXPORT casadi_int H_n_in(void) { return 2;}

CASADI_SYMBOL_EXPORT casadi_int H_n_out(void) { return 1;}

CASADI_SYMBOL_EXPORT casadi_real H_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* H_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "a_b";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* H_name_out(casadi_int i) {
  switch (i) {
    case 0: return "H";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* H_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s2;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* H_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s3;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int H_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 2;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int H_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 2*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* C:(q[2],qd[2],a_b[10])->(C[2x2]) */
static int casadi_f3(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14, a15, a16, a17;
  a00=-5.0000000000000000e-01;
  a01=arg[1]? arg[1][0] : 0;
  a02=arg[1]? arg[1][1] : 0;
  a03=(a01+a02);
  a04=arg[0]? arg[0][1] : 0;
  a05=cos(a04);
  a06=-8.0000000000000004e-01;
  a04=sin(a04);
  a07=(a06*a04);
  a08=(a05*a07);
  a09=1.;
  a10=8.0000000000000004e-01;
  a11=(a10*a05);
  a09=(a09+a11);
  a11=(a04*a09);
  a08=(a08+a11);
  a08=(a03*a08);
  a11=(a06*a01);
  a11=(a11*a04);
  a12=(a05*a11);
  a13=(a10*a01);
  a13=(a13*a05);
  a01=(a01+a13);
  a13=(a01*a04);
  a12=(a12+a13);
  a13=(a08-a12);
  a13=(a00*a13);
  a14=5.0000000000000000e-01;
  a15=(a14*a08);
  a13=(a13+a15);
  a15=(a14*a12);
  a13=(a13+a15);
  a16=(a13-a08);
  a17=arg[2]? arg[2][5] : 0;
  a16=(a16*a17);
  a09=(a05*a09);
  a07=(a04*a07);
  a09=(a09-a07);
  a09=(a03*a09);
  a07=(a14*a09);
  a05=(a05*a01);
  a11=(a11*a04);
  a05=(a05-a11);
  a10=(a10*a02);
  a05=(a05+a10);
  a10=(a14*a05);
  a07=(a07+a10);
  a02=(a05-a09);
  a02=(a00*a02);
  a07=(a07-a02);
  a02=(a07-a09);
  a11=arg[2]? arg[2][6] : 0;
  a02=(a02*a11);
  a16=(a16+a02);
  if (res[0]!=0) res[0][0]=a16;
  a13=(a13*a17);
  a06=(a06*a03);
  a07=(a07+a06);
  a07=(a07*a11);
  a13=(a13+a07);
  if (res[0]!=0) res[0][1]=a13;
  a00=(a00*a12);
  a00=(a00+a15);
  a08=(a00-a08);
  a08=(a08*a17);
  a15=4.0000000000000002e-01;
  a15=(a15*a03);
  a15=(a15+a10);
  a05=(a06+a05);
  a14=(a14*a05);
  a15=(a15-a14);
  a09=(a15-a09);
  a09=(a09*a11);
  a08=(a08+a09);
  if (res[0]!=0) res[0][2]=a08;
  a00=(a00*a17);
  a15=(a15+a06);
  a15=(a15*a11);
  a00=(a00+a15);
  if (res[0]!=0) res[0][3]=a00;
  return 0;
}

CASADI_SYMBOL_EXPORT int C(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f3(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int C_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void C_release(int mem) {
}

CASADI_SYMBOL_EXPORT void C_incref(void) {
}

CASADI_SYMBOL_EXPORT void C_decref(void) {
}

CASADI_SYMBOL_EXPORT casadi_int C_n_in(void) { return 3;}

CASADI_SYMBOL_EXPORT casadi_int C_n_out(void) { return 1;}

CASADI_SYMBOL_EXPORT casadi_real C_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* C_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "a_b";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* C_name_out(casadi_int i) {
  switch (i) {
    case 0: return "C";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* C_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    case 2: return casadi_s2;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* C_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s3;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int C_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 3;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int C_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 3*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* G:(q[2],a_b[10])->(G[2]) */
static int casadi_f4(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a0, a1, a2, a3, a4, a5, a6;
  a0=9.8100000000000005e+00;
  a1=arg[0]? arg[0][0] : 0;
  a2=cos(a1);
  a2=(a0*a2);
  a3=arg[1]? arg[1][0] : 0;
  a3=(a2*a3);
  a1=sin(a1);
  a0=(a0*a1);
  a1=arg[1]? arg[1][1] : 0;
  a1=(a0*a1);
  a3=(a3-a1);
  a1=arg[0]? arg[0][1] : 0;
  a4=cos(a1);
  a5=(a4*a2);
  a1=sin(a1);
  a6=(a1*a0);
  a5=(a5-a6);
  a6=arg[1]? arg[1][5] : 0;
  a5=(a5*a6);
  a3=(a3+a5);
  a4=(a4*a0);
  a2=(a2*a1);
  a4=(a4+a2);
  a2=arg[1]? arg[1][6] : 0;
  a4=(a4*a2);
  a3=(a3-a4);
  if (res[0]!=0) res[0][0]=a3;
  a5=(a5-a4);
  if (res[0]!=0) res[0][1]=a5;
  return 0;
}

CASADI_SYMBOL_EXPORT int G(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f4(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int G_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void G_release(int mem) {
}

CASADI_SYMBOL_EXPORT void G_incref(void) {
}

CASADI_SYMBOL_EXPORT void G_decref(void) {
}

CASADI_SYMBOL_EXPORT casadi_int G_n_in(void) { return 2;}

CASADI_SYMBOL_EXPORT casadi_int G_n_out(void) { return 1;}

CASADI_SYMBOL_EXPORT casadi_real G_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* G_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "a_b";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* G_name_out(casadi_int i) {
  switch (i) {
    case 0: return "G";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* G_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s2;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* G_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int G_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 2;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int G_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 2*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* inverse_dynamics:(q[2],qd[2],qdd[2],a_b[10])->(tau[2]) */
static int casadi_f5(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14, a15, a16, a17;
  a00=arg[2]? arg[2][0] : 0;
  a01=9.8100000000000005e+00;
  a02=arg[0]? arg[0][0] : 0;
  a03=cos(a02);
  a03=(a01*a03);
  a03=(a00+a03);
  a04=(a00+a03);
  a05=arg[3]? arg[3][0] : 0;
  a04=(a04*a05);
  a05=arg[1]? arg[1][0] : 0;
  a06=casadi_sq(a05);
  a02=sin(a02);
  a01=(a01*a02);
  a02=(a06-a01);
  a02=(a02-a06);
  a06=arg[3]? arg[3][1] : 0;
  a02=(a02*a06);
  a04=(a04+a02);
  a02=arg[3]? arg[3][2] : 0;
  a02=(a00*a02);
  a04=(a04+a02);
  a02=arg[3]? arg[3][3] : 0;
  a02=(a05*a02);
  a04=(a04+a02);
  a02=100.;
  a06=(a02*a05);
  a06=tanh(a06);
  a07=arg[3]? arg[3][4] : 0;
  a06=(a06*a07);
  a04=(a04+a06);
  a06=arg[0]? arg[0][1] : 0;
  a07=cos(a06);
  a08=8.0000000000000004e-01;
  a09=(a08*a00);
  a09=(a09*a07);
  a03=(a03+a09);
  a09=(a07*a03);
  a10=-8.0000000000000004e-01;
  a11=(a10*a00);
  a06=sin(a06);
  a11=(a11*a06);
  a01=(a01+a11);
  a11=(a01*a06);
  a09=(a09-a11);
  a11=arg[2]? arg[2][1] : 0;
  a12=(a08*a11);
  a09=(a09+a12);
  a12=arg[1]? arg[1][1] : 0;
  a13=(a10*a05);
  a13=(a13*a06);
  a14=(a07*a13);
  a15=(a08*a05);
  a15=(a15*a07);
  a15=(a05+a15);
  a16=(a15*a06);
  a14=(a14+a16);
  a16=(a12*a14);
  a09=(a09-a16);
  a05=(a05+a12);
  a14=(a14*a05);
  a09=(a09+a14);
  a00=(a00+a11);
  a11=1.;
  a14=(a08*a07);
  a11=(a11+a14);
  a14=(a07*a11);
  a10=(a10*a06);
  a16=(a06*a10);
  a14=(a14-a16);
  a16=(a00*a14);
  a16=(a09+a16);
  a17=casadi_sq(a05);
  a10=(a07*a10);
  a11=(a06*a11);
  a10=(a10+a11);
  a11=(a17*a10);
  a16=(a16-a11);
  a11=arg[3]? arg[3][5] : 0;
  a16=(a16*a11);
  a04=(a04+a16);
  a15=(a07*a15);
  a13=(a13*a06);
  a15=(a15-a13);
  a13=(a08*a12);
  a15=(a15+a13);
  a16=(a05*a15);
  a07=(a07*a01);
  a03=(a03*a06);
  a07=(a07+a03);
  a15=(a12*a15);
  a05=(a05*a13);
  a15=(a15-a05);
  a07=(a07+a15);
  a16=(a16-a07);
  a14=(a17*a14);
  a14=(a16-a14);
  a10=(a00*a10);
  a14=(a14-a10);
  a10=arg[3]? arg[3][6] : 0;
  a14=(a14*a10);
  a04=(a04+a14);
  a14=arg[3]? arg[3][7] : 0;
  a14=(a00*a14);
  a04=(a04+a14);
  if (res[0]!=0) res[0][0]=a04;
  a00=(a08*a00);
  a09=(a09+a00);
  a09=(a09*a11);
  a08=(a08*a17);
  a16=(a16-a08);
  a16=(a16*a10);
  a09=(a09+a16);
  a09=(a09+a14);
  a14=arg[3]? arg[3][8] : 0;
  a14=(a12*a14);
  a09=(a09+a14);
  a02=(a02*a12);
  a02=tanh(a02);
  a12=arg[3]? arg[3][9] : 0;
  a02=(a02*a12);
  a09=(a09+a02);
  if (res[0]!=0) res[0][1]=a09;
  return 0;
}

CASADI_SYMBOL_EXPORT int inverse_dynamics(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f5(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int inverse_dynamics_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void inverse_dynamics_release(int mem) {
}

CASADI_SYMBOL_EXPORT void inverse_dynamics_incref(void) {
}

CASADI_SYMBOL_EXPORT void inverse_dynamics_decref(void) {
}

CASADI_SYMBOL_EXPORT casadi_int inverse_dynamics_n_in(void) { return 4;}

CASADI_SYMBOL_EXPORT casadi_int inverse_dynamics_n_out(void) { return 1;}

CASADI_SYMBOL_EXPORT casadi_real inverse_dynamics_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* inverse_dynamics_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "qdd";
    case 3: return "a_b";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* inverse_dynamics_name_out(casadi_int i) {
  switch (i) {
    case 0: return "tau";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* inverse_dynamics_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    case 2: return casadi_s0;
    case 3: return casadi_s2;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* inverse_dynamics_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int inverse_dynamics_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 4;
  if (sz_res) *sz_res = 1;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int inverse_dynamics_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 4*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 1*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* adaptive_step:(q[2],qd[2],q_des[2],qd_des[2],qdd_des[2],a_hat[10],lam[2],kd[2],gamma_inv[10],dt,adapt,a_min[10],tau_max[2])->(tau_a[2],tau_d[2],s[2],a_next[10],eps[2],tau_cmd[2]) */
static int casadi_f6(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  casadi_real a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34, a35;
  casadi_real a36, a37, a38, a39, a40, a41, a42, a43, a44, a45, a46, a47;
  casadi_real a48, a49, a50, a51, a52, a53, a54, a55, a56;
  a00=arg[4]? arg[4][0] : 0;
  a01=arg[6]? arg[6][0] : 0;
  a02=arg[1]? arg[1][0] : 0;
  a03=arg[3]? arg[3][0] : 0;
  a04=(a02-a03);
  a04=(a01*a04);
  a04=(a00-a04);
  a05=9.8100000000000005e+00;
  a06=arg[0]? arg[0][0] : 0;
  a07=cos(a06);
  a07=(a05*a07);
  a07=(a04+a07);
  a08=(a04+a07);
  a09=arg[5]? arg[5][0] : 0;
  a10=(a08*a09);
  a11=arg[2]? arg[2][0] : 0;
  a12=(a06-a11);
  a12=(a01*a12);
  a12=(a03-a12);
  a13=(a02*a12);
  a14=sin(a06);
  a14=(a05*a14);
  a15=(a13-a14);
  a15=(a15-a13);
  a13=arg[5]? arg[5][1] : 0;
  a16=(a15*a13);
  a10=(a10+a16);
  a16=arg[5]? arg[5][2] : 0;
  a17=(a04*a16);
  a10=(a10+a17);
  a17=arg[5]? arg[5][3] : 0;
  a18=(a12*a17);
  a10=(a10+a18);
  a18=100.;
  a19=(a18*a12);
  a19=tanh(a19);
  a20=arg[5]? arg[5][4] : 0;
  a21=(a19*a20);
  a10=(a10+a21);
  a21=arg[0]? arg[0][1] : 0;
  a22=cos(a21);
  a23=8.0000000000000004e-01;
  a24=(a23*a04);
  a24=(a24*a22);
  a07=(a07+a24);
  a24=(a22*a07);
  a25=sin(a21);
  a26=-8.0000000000000004e-01;
  a27=(a26*a04);
  a27=(a27*a25);
  a14=(a14+a27);
  a27=(a25*a14);
  a24=(a24-a27);
  a27=arg[4]? arg[4][1] : 0;
  a28=arg[6]? arg[6][1] : 0;
  a29=arg[1]? arg[1][1] : 0;
  a30=arg[3]? arg[3][1] : 0;
  a31=(a29-a30);
  a31=(a28*a31);
  a31=(a27-a31);
  a32=(a23*a31);
  a24=(a24+a32);
  a32=arg[2]? arg[2][1] : 0;
  a33=(a21-a32);
  a33=(a28*a33);
  a33=(a30-a33);
  a34=(a26*a02);
  a34=(a34*a25);
  a35=(a22*a34);
  a36=(a23*a02);
  a36=(a36*a22);
  a36=(a02+a36);
  a37=(a36*a25);
  a35=(a35+a37);
  a37=(a33*a35);
  a24=(a24-a37);
  a37=-5.0000000000000000e-01;
  a38=(a02+a29);
  a39=(a26*a12);
  a39=(a39*a25);
  a40=(a22*a39);
  a41=(a23*a12);
  a41=(a41*a22);
  a41=(a12+a41);
  a42=(a25*a41);
  a40=(a40+a42);
  a40=(a38*a40);
  a42=(a12+a33);
  a35=(a35*a42);
  a43=(a40-a35);
  a43=(a37*a43);
  a24=(a24+a43);
  a43=5.0000000000000000e-01;
  a40=(a43*a40);
  a24=(a24+a40);
  a35=(a43*a35);
  a24=(a24+a35);
  a35=(a38*a42);
  a40=(a26*a25);
  a44=(a22*a40);
  a45=1.;
  a46=(a23*a22);
  a46=(a45+a46);
  a47=(a25*a46);
  a44=(a44+a47);
  a47=(a35*a44);
  a47=(a24-a47);
  a46=(a22*a46);
  a40=(a25*a40);
  a46=(a46-a40);
  a31=(a04+a31);
  a40=(a46*a31);
  a47=(a47+a40);
  a40=arg[5]? arg[5][5] : 0;
  a48=(a47*a40);
  a10=(a10+a48);
  a41=(a22*a41);
  a39=(a25*a39);
  a41=(a41-a39);
  a39=(a23*a33);
  a41=(a41+a39);
  a41=(a38*a41);
  a48=(a43*a41);
  a36=(a22*a36);
  a34=(a34*a25);
  a36=(a36-a34);
  a34=(a23*a29);
  a36=(a36+a34);
  a42=(a36*a42);
  a43=(a43*a42);
  a48=(a48+a43);
  a22=(a22*a14);
  a25=(a25*a07);
  a22=(a22+a25);
  a36=(a33*a36);
  a38=(a38*a39);
  a36=(a36-a38);
  a22=(a22+a36);
  a42=(a42-a41);
  a37=(a37*a42);
  a22=(a22+a37);
  a48=(a48-a22);
  a46=(a35*a46);
  a46=(a48-a46);
  a44=(a44*a31);
  a46=(a46-a44);
  a44=arg[5]? arg[5][6] : 0;
  a22=(a46*a44);
  a10=(a10+a22);
  a22=arg[5]? arg[5][7] : 0;
  a37=(a31*a22);
  a10=(a10+a37);
  a42=arg[7]? arg[7][0] : 0;
  a41=(a02-a12);
  a36=(a42*a41);
  a10=(a10-a36);
  a06=(a06+a21);
  a06=(a06+a02);
  a06=(a06+a29);
  a06=(a06+a11);
  a06=(a06+a32);
  a06=(a06+a03);
  a06=(a06+a30);
  a06=(a06+a00);
  a06=(a06+a27);
  a06=(a06+a09);
  a06=(a06+a13);
  a06=(a06+a16);
  a06=(a06+a17);
  a06=(a06+a20);
  a06=(a06+a40);
  a06=(a06+a44);
  a06=(a06+a22);
  a02=arg[5]? arg[5][8] : 0;
  a06=(a06+a02);
  a21=arg[5]? arg[5][9] : 0;
  a06=(a06+a21);
  a06=(a06+a01);
  a06=(a06+a28);
  a06=(a06+a42);
  a42=arg[7]? arg[7][1] : 0;
  a06=(a06+a42);
  a28=arg[8]? arg[8][0] : 0;
  a06=(a06+a28);
  a01=arg[8]? arg[8][1] : 0;
  a06=(a06+a01);
  a36=arg[8]? arg[8][2] : 0;
  a06=(a06+a36);
  a38=arg[8]? arg[8][3] : 0;
  a06=(a06+a38);
  a39=arg[8]? arg[8][4] : 0;
  a06=(a06+a39);
  a25=arg[8]? arg[8][5] : 0;
  a06=(a06+a25);
  a07=arg[8]? arg[8][6] : 0;
  a06=(a06+a07);
  a14=arg[8]? arg[8][7] : 0;
  a06=(a06+a14);
  a43=arg[8]? arg[8][8] : 0;
  a06=(a06+a43);
  a34=arg[8]? arg[8][9] : 0;
  a06=(a06+a34);
  a49=arg[9]? arg[9][0] : 0;
  a06=(a06+a49);
  a50=arg[10]? arg[10][0] : 0;
  a06=(a06+a50);
  a06=casadi_fabs(a06);
  a51=casadi_inf;
  a06=(a06<a51);
  a06=(!a06);
  a51=casadi_nan;
  a06=(a06?a51:0);
  a51=(a10+a06);
  if (res[0]!=0) res[0][0]=a51;
  a51=(a23*a31);
  a24=(a24+a51);
  a51=(a24*a40);
  a35=(a23*a35);
  a48=(a48-a35);
  a35=(a48*a44);
  a51=(a51+a35);
  a51=(a51+a37);
  a37=(a33*a02);
  a51=(a51+a37);
  a37=(a18*a33);
  a37=tanh(a37);
  a35=(a37*a21);
  a51=(a51+a35);
  a29=(a29-a33);
  a42=(a42*a29);
  a51=(a51-a42);
  a42=(a51+a06);
  if (res[0]!=0) res[0][1]=a42;
  a42=cos(a11);
  a42=(a05*a42);
  a42=(a00+a42);
  a35=(a00+a42);
  a35=(a35*a09);
  a52=casadi_sq(a03);
  a11=sin(a11);
  a05=(a05*a11);
  a11=(a52-a05);
  a11=(a11-a52);
  a11=(a11*a13);
  a35=(a35+a11);
  a11=(a00*a16);
  a35=(a35+a11);
  a11=(a03*a17);
  a35=(a35+a11);
  a11=(a18*a03);
  a11=tanh(a11);
  a11=(a11*a20);
  a35=(a35+a11);
  a11=cos(a32);
  a52=(a23*a00);
  a52=(a52*a11);
  a42=(a42+a52);
  a52=(a11*a42);
  a53=(a26*a00);
  a32=sin(a32);
  a53=(a53*a32);
  a05=(a05+a53);
  a53=(a05*a32);
  a52=(a52-a53);
  a53=(a23*a27);
  a52=(a52+a53);
  a53=(a26*a03);
  a53=(a53*a32);
  a54=(a11*a53);
  a55=(a23*a03);
  a55=(a55*a11);
  a55=(a03+a55);
  a56=(a55*a32);
  a54=(a54+a56);
  a56=(a30*a54);
  a52=(a52-a56);
  a03=(a03+a30);
  a54=(a54*a03);
  a52=(a52+a54);
  a00=(a00+a27);
  a27=(a23*a11);
  a45=(a45+a27);
  a27=(a11*a45);
  a26=(a26*a32);
  a54=(a32*a26);
  a27=(a27-a54);
  a54=(a00*a27);
  a54=(a52+a54);
  a56=casadi_sq(a03);
  a26=(a11*a26);
  a45=(a32*a45);
  a26=(a26+a45);
  a45=(a56*a26);
  a54=(a54-a45);
  a54=(a54*a40);
  a35=(a35+a54);
  a55=(a11*a55);
  a53=(a53*a32);
  a55=(a55-a53);
  a53=(a23*a30);
  a55=(a55+a53);
  a54=(a03*a55);
  a11=(a11*a05);
  a42=(a42*a32);
  a11=(a11+a42);
  a55=(a30*a55);
  a03=(a03*a53);
  a55=(a55-a03);
  a11=(a11+a55);
  a54=(a54-a11);
  a27=(a56*a27);
  a27=(a54-a27);
  a26=(a00*a26);
  a27=(a27-a26);
  a27=(a27*a44);
  a35=(a35+a27);
  a27=(a00*a22);
  a35=(a35+a27);
  a26=(a35+a06);
  if (res[1]!=0) res[1][0]=a26;
  a00=(a23*a00);
  a52=(a52+a00);
  a52=(a52*a40);
  a23=(a23*a56);
  a54=(a54-a23);
  a54=(a54*a44);
  a52=(a52+a54);
  a52=(a52+a27);
  a27=(a30*a02);
  a52=(a52+a27);
  a18=(a18*a30);
  a18=tanh(a18);
  a18=(a18*a21);
  a52=(a52+a18);
  a18=(a52+a06);
  if (res[1]!=0) res[1][1]=a18;
  a18=(a41+a06);
  if (res[2]!=0) res[2][0]=a18;
  a18=(a29+a06);
  if (res[2]!=0) res[2][1]=a18;
  a50=(a50*a49);
  a28=(a50*a28);
  a08=(a08*a41);
  a28=(a28*a08);
  a09=(a09-a28);
  a28=arg[11]? arg[11][0] : 0;
  a08=(a09<a28);
  a28=(a08?a28:0);
  a08=(!a08);
  a08=(a08?a09:0);
  a28=(a28+a08);
  a28=(a28+a06);
  if (res[3]!=0) res[3][0]=a28;
  a01=(a50*a01);
  a15=(a15*a41);
  a01=(a01*a15);
  a13=(a13-a01);
  a01=arg[11]? arg[11][1] : 0;
  a15=(a13<a01);
  a01=(a15?a01:0);
  a15=(!a15);
  a15=(a15?a13:0);
  a01=(a01+a15);
  a01=(a01+a06);
  if (res[3]!=0) res[3][1]=a01;
  a36=(a50*a36);
  a04=(a04*a41);
  a36=(a36*a04);
  a16=(a16-a36);
  a36=arg[11]? arg[11][2] : 0;
  a04=(a16<a36);
  a36=(a04?a36:0);
  a04=(!a04);
  a04=(a04?a16:0);
  a36=(a36+a04);
  a36=(a36+a06);
  if (res[3]!=0) res[3][2]=a36;
  a38=(a50*a38);
  a12=(a12*a41);
  a38=(a38*a12);
  a17=(a17-a38);
  a38=arg[11]? arg[11][3] : 0;
  a12=(a17<a38);
  a38=(a12?a38:0);
  a12=(!a12);
  a12=(a12?a17:0);
  a38=(a38+a12);
  a38=(a38+a06);
  if (res[3]!=0) res[3][3]=a38;
  a39=(a50*a39);
  a19=(a19*a41);
  a39=(a39*a19);
  a20=(a20-a39);
  a39=arg[11]? arg[11][4] : 0;
  a19=(a20<a39);
  a39=(a19?a39:0);
  a19=(!a19);
  a19=(a19?a20:0);
  a39=(a39+a19);
  a39=(a39+a06);
  if (res[3]!=0) res[3][4]=a39;
  a25=(a50*a25);
  a47=(a47*a41);
  a24=(a24*a29);
  a47=(a47+a24);
  a25=(a25*a47);
  a40=(a40-a25);
  a25=arg[11]? arg[11][5] : 0;
  a47=(a40<a25);
  a25=(a47?a25:0);
  a47=(!a47);
  a47=(a47?a40:0);
  a25=(a25+a47);
  a25=(a25+a06);
  if (res[3]!=0) res[3][5]=a25;
  a07=(a50*a07);
  a46=(a46*a41);
  a48=(a48*a29);
  a46=(a46+a48);
  a07=(a07*a46);
  a44=(a44-a07);
  a07=arg[11]? arg[11][6] : 0;
  a46=(a44<a07);
  a07=(a46?a07:0);
  a46=(!a46);
  a46=(a46?a44:0);
  a07=(a07+a46);
  a07=(a07+a06);
  if (res[3]!=0) res[3][6]=a07;
  a14=(a50*a14);
  a41=(a31*a41);
  a31=(a31*a29);
  a41=(a41+a31);
  a14=(a14*a41);
  a22=(a22-a14);
  a14=arg[11]? arg[11][7] : 0;
  a41=(a22<a14);
  a14=(a41?a14:0);
  a41=(!a41);
  a41=(a41?a22:0);
  a14=(a14+a41);
  a14=(a14+a06);
  if (res[3]!=0) res[3][7]=a14;
  a43=(a50*a43);
  a33=(a33*a29);
  a43=(a43*a33);
  a02=(a02-a43);
  a43=arg[11]? arg[11][8] : 0;
  a33=(a02<a43);
  a43=(a33?a43:0);
  a33=(!a33);
  a33=(a33?a02:0);
  a43=(a43+a33);
  a43=(a43+a06);
  if (res[3]!=0) res[3][8]=a43;
  a50=(a50*a34);
  a37=(a37*a29);
  a50=(a50*a37);
  a21=(a21-a50);
  a50=arg[11]? arg[11][9] : 0;
  a37=(a21<a50);
  a50=(a37?a50:0);
  a37=(!a37);
  a37=(a37?a21:0);
  a50=(a50+a37);
  a50=(a50+a06);
  if (res[3]!=0) res[3][9]=a50;
  a35=(a10-a35);
  a35=(a35+a06);
  if (res[4]!=0) res[4][0]=a35;
  a52=(a51-a52);
  a52=(a52+a06);
  if (res[4]!=0) res[4][1]=a52;
  a52=arg[12]? arg[12][0] : 0;
  a35=(a52<a10);
  a50=(a35?a52:0);
  a35=(!a35);
  a52=(-a52);
  a37=(a10<a52);
  a52=(a37?a52:0);
  a37=(!a37);
  a37=(a37?a10:0);
  a52=(a52+a37);
  a35=(a35?a52:0);
  a50=(a50+a35);
  a50=(a50+a06);
  if (res[5]!=0) res[5][0]=a50;
  a50=arg[12]? arg[12][1] : 0;
  a35=(a50<a51);
  a52=(a35?a50:0);
  a35=(!a35);
  a50=(-a50);
  a37=(a51<a50);
  a50=(a37?a50:0);
  a37=(!a37);
  a37=(a37?a51:0);
  a50=(a50+a37);
  a35=(a35?a50:0);
  a52=(a52+a35);
  a52=(a52+a06);
  if (res[5]!=0) res[5][1]=a52;
  return 0;
}

CASADI_SYMBOL_EXPORT int adaptive_step(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f6(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int adaptive_step_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void adaptive_step_release(int mem) {
}

CASADI_SYMBOL_EXPORT void adaptive_step_incref(void) {
}

CASADI_SYMBOL_EXPORT void adaptive_step_decref(void) {
}

CASADI_SYMBOL_EXPORT casadi_int adaptive_step_n_in(void) { return 13;}

CASADI_SYMBOL_EXPORT casadi_int adaptive_step_n_out(void) { return 6;}

CASADI_SYMBOL_EXPORT casadi_real adaptive_step_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* adaptive_step_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "q_des";
    case 3: return "qd_des";
    case 4: return "qdd_des";
    case 5: return "a_hat";
    case 6: return "lam";
    case 7: return "kd";
    case 8: return "gamma_inv";
    case 9: return "dt";
    case 10: return "adapt";
    case 11: return "a_min";
    case 12: return "tau_max";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* adaptive_step_name_out(casadi_int i) {
  switch (i) {
    case 0: return "tau_a";
    case 1: return "tau_d";
    case 2: return "s";
    case 3: return "a_next";
    case 4: return "eps";
    case 5: return "tau_cmd";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* adaptive_step_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    case 2: return casadi_s0;
    case 3: return casadi_s0;
    case 4: return casadi_s0;
    case 5: return casadi_s2;
    case 6: return casadi_s0;
    case 7: return casadi_s0;
    case 8: return casadi_s2;
    case 9: return casadi_s4;
    case 10: return casadi_s4;
    case 11: return casadi_s2;
    case 12: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* adaptive_step_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    case 2: return casadi_s0;
    case 3: return casadi_s2;
    case 4: return casadi_s0;
    case 5: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int adaptive_step_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 13;
  if (sz_res) *sz_res = 6;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int adaptive_step_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 13*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 6*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* pdff_step:(q[2],qd[2],q_des[2],qd_des[2],qdd_des[2],a_bar[10],kp[2],kd[2])->(tau_a[2],tau_d[2]) */
static int casadi_f7(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  casadi_real a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34, a35;
  casadi_real a36, a37, a38, a39, a40, a41, a42, a43, a44, a45;
  a00=arg[4]? arg[4][0] : 0;
  a01=arg[6]? arg[6][0] : 0;
  a02=arg[0]? arg[0][0] : 0;
  a03=arg[2]? arg[2][0] : 0;
  a04=(a02-a03);
  a04=(a01*a04);
  a04=(a00-a04);
  a05=arg[7]? arg[7][0] : 0;
  a06=arg[1]? arg[1][0] : 0;
  a07=arg[3]? arg[3][0] : 0;
  a08=(a06-a07);
  a08=(a05*a08);
  a04=(a04-a08);
  a08=9.8100000000000005e+00;
  a09=cos(a03);
  a09=(a08*a09);
  a10=(a04+a09);
  a11=(a04+a10);
  a12=arg[5]? arg[5][0] : 0;
  a11=(a11*a12);
  a13=casadi_sq(a07);
  a14=sin(a03);
  a08=(a08*a14);
  a14=(a13-a08);
  a14=(a14-a13);
  a13=arg[5]? arg[5][1] : 0;
  a14=(a14*a13);
  a11=(a11+a14);
  a15=arg[5]? arg[5][2] : 0;
  a16=(a04*a15);
  a11=(a11+a16);
  a16=arg[5]? arg[5][3] : 0;
  a17=(a07*a16);
  a11=(a11+a17);
  a18=100.;
  a19=(a18*a07);
  a19=tanh(a19);
  a20=arg[5]? arg[5][4] : 0;
  a19=(a19*a20);
  a11=(a11+a19);
  a21=arg[2]? arg[2][1] : 0;
  a22=cos(a21);
  a23=8.0000000000000004e-01;
  a24=(a23*a04);
  a24=(a24*a22);
  a10=(a10+a24);
  a24=(a22*a10);
  a25=-8.0000000000000004e-01;
  a26=(a25*a04);
  a27=sin(a21);
  a26=(a26*a27);
  a26=(a08+a26);
  a28=(a26*a27);
  a24=(a24-a28);
  a28=arg[4]? arg[4][1] : 0;
  a29=arg[6]? arg[6][1] : 0;
  a30=arg[0]? arg[0][1] : 0;
  a31=(a30-a21);
  a31=(a29*a31);
  a31=(a28-a31);
  a32=arg[7]? arg[7][1] : 0;
  a33=arg[1]? arg[1][1] : 0;
  a34=arg[3]? arg[3][1] : 0;
  a35=(a33-a34);
  a35=(a32*a35);
  a31=(a31-a35);
  a35=(a23*a31);
  a24=(a24+a35);
  a35=(a25*a07);
  a35=(a35*a27);
  a36=(a22*a35);
  a37=(a23*a07);
  a37=(a37*a22);
  a37=(a07+a37);
  a38=(a37*a27);
  a36=(a36+a38);
  a38=(a34*a36);
  a24=(a24-a38);
  a39=(a07+a34);
  a36=(a36*a39);
  a24=(a24+a36);
  a04=(a04+a31);
  a31=1.;
  a40=(a23*a22);
  a31=(a31+a40);
  a40=(a22*a31);
  a41=(a25*a27);
  a42=(a27*a41);
  a40=(a40-a42);
  a42=(a04*a40);
  a42=(a24+a42);
  a43=casadi_sq(a39);
  a41=(a22*a41);
  a31=(a27*a31);
  a41=(a41+a31);
  a31=(a43*a41);
  a42=(a42-a31);
  a44=arg[5]? arg[5][5] : 0;
  a42=(a42*a44);
  a11=(a11+a42);
  a37=(a22*a37);
  a35=(a35*a27);
  a37=(a37-a35);
  a35=(a23*a34);
  a37=(a37+a35);
  a42=(a39*a37);
  a26=(a22*a26);
  a10=(a10*a27);
  a26=(a26+a10);
  a37=(a34*a37);
  a39=(a39*a35);
  a37=(a37-a39);
  a26=(a26+a37);
  a26=(a42-a26);
  a39=(a43*a40);
  a35=(a26-a39);
  a10=(a04*a41);
  a35=(a35-a10);
  a10=arg[5]? arg[5][6] : 0;
  a35=(a35*a10);
  a11=(a11+a35);
  a35=arg[5]? arg[5][7] : 0;
  a45=(a04*a35);
  a11=(a11+a45);
  a02=(a02+a30);
  a02=(a02+a06);
  a02=(a02+a33);
  a02=(a02+a03);
  a02=(a02+a21);
  a02=(a02+a07);
  a02=(a02+a34);
  a02=(a02+a00);
  a02=(a02+a28);
  a02=(a02+a12);
  a02=(a02+a13);
  a02=(a02+a15);
  a02=(a02+a16);
  a02=(a02+a20);
  a02=(a02+a44);
  a02=(a02+a10);
  a02=(a02+a35);
  a20=arg[5]? arg[5][8] : 0;
  a02=(a02+a20);
  a16=arg[5]? arg[5][9] : 0;
  a02=(a02+a16);
  a02=(a02+a01);
  a02=(a02+a29);
  a02=(a02+a05);
  a02=(a02+a32);
  a02=casadi_fabs(a02);
  a32=casadi_inf;
  a02=(a02<a32);
  a02=(!a02);
  a32=casadi_nan;
  a02=(a02?a32:0);
  a11=(a11+a02);
  if (res[0]!=0) res[0][0]=a11;
  a04=(a23*a04);
  a24=(a24+a04);
  a24=(a24*a44);
  a43=(a23*a43);
  a26=(a26-a43);
  a26=(a26*a10);
  a24=(a24+a26);
  a24=(a24+a45);
  a20=(a34*a20);
  a24=(a24+a20);
  a18=(a18*a34);
  a18=tanh(a18);
  a18=(a18*a16);
  a24=(a24+a18);
  a24=(a24+a02);
  if (res[0]!=0) res[0][1]=a24;
  a09=(a00+a09);
  a24=(a00+a09);
  a24=(a24*a12);
  a24=(a24+a14);
  a15=(a00*a15);
  a24=(a24+a15);
  a24=(a24+a17);
  a24=(a24+a19);
  a19=(a23*a00);
  a19=(a19*a22);
  a09=(a09+a19);
  a19=(a22*a09);
  a25=(a25*a00);
  a25=(a25*a27);
  a08=(a08+a25);
  a25=(a08*a27);
  a19=(a19-a25);
  a25=(a23*a28);
  a19=(a19+a25);
  a19=(a19-a38);
  a19=(a19+a36);
  a00=(a00+a28);
  a40=(a00*a40);
  a40=(a19+a40);
  a40=(a40-a31);
  a40=(a40*a44);
  a24=(a24+a40);
  a22=(a22*a08);
  a09=(a09*a27);
  a22=(a22+a09);
  a22=(a22+a37);
  a42=(a42-a22);
  a39=(a42-a39);
  a41=(a00*a41);
  a39=(a39-a41);
  a39=(a39*a10);
  a24=(a24+a39);
  a35=(a00*a35);
  a24=(a24+a35);
  a24=(a24+a02);
  if (res[1]!=0) res[1][0]=a24;
  a23=(a23*a00);
  a19=(a19+a23);
  a19=(a19*a44);
  a42=(a42-a43);
  a42=(a42*a10);
  a19=(a19+a42);
  a19=(a19+a35);
  a19=(a19+a20);
  a19=(a19+a18);
  a19=(a19+a02);
  if (res[1]!=0) res[1][1]=a19;
  return 0;
}

CASADI_SYMBOL_EXPORT int pdff_step(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f7(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int pdff_step_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void pdff_step_release(int mem) {
}

CASADI_SYMBOL_EXPORT void pdff_step_incref(void) {
}

CASADI_SYMBOL_EXPORT void pdff_step_decref(void) {
}

CASADI_SYMBOL_EXPORT casadi_int pdff_step_n_in(void) { return 8;}

CASADI_SYMBOL_EXPORT casadi_int pdff_step_n_out(void) { return 2;}

CASADI_SYMBOL_EXPORT casadi_real pdff_step_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* pdff_step_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "q_des";
    case 3: return "qd_des";
    case 4: return "qdd_des";
    case 5: return "a_bar";
    case 6: return "kp";
    case 7: return "kd";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* pdff_step_name_out(casadi_int i) {
  switch (i) {
    case 0: return "tau_a";
    case 1: return "tau_d";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* pdff_step_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    case 2: return casadi_s0;
    case 3: return casadi_s0;
    case 4: return casadi_s0;
    case 5: return casadi_s2;
    case 6: return casadi_s0;
    case 7: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* pdff_step_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int pdff_step_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 8;
  if (sz_res) *sz_res = 2;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int pdff_step_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 8*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 2*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}

/* momentum:(q[2],qd[2],a_b[10])->(p[2],beta[2]) */
static int casadi_f8(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19;
  a00=arg[0]? arg[0][1] : 0;
  a01=cos(a00);
  a02=arg[1]? arg[1][0] : 0;
  a03=arg[1]? arg[1][1] : 0;
  a04=(a02+a03);
  a05=arg[2]? arg[2][5] : 0;
  a06=(a04*a05);
  a07=(a01*a06);
  a00=sin(a00);
  a08=arg[2]? arg[2][6] : 0;
  a09=(a04*a08);
  a10=(a00*a09);
  a07=(a07-a10);
  a10=-8.0000000000000004e-01;
  a11=(a01*a09);
  a12=(a00*a06);
  a11=(a11+a12);
  a12=(a00*a11);
  a12=(a10*a12);
  a12=(a07-a12);
  a13=8.0000000000000004e-01;
  a14=(a01*a07);
  a14=(a13*a14);
  a12=(a12+a14);
  a04=(2.*a04);
  a14=5.0000000000000000e-01;
  a15=arg[2]? arg[2][7] : 0;
  a15=(a14*a15);
  a04=(a04*a15);
  a10=(a10*a02);
  a15=(a10*a00);
  a16=(a01*a15);
  a17=(a13*a02);
  a18=(a17*a01);
  a18=(a02+a18);
  a19=(a18*a00);
  a16=(a16+a19);
  a16=(a16*a08);
  a04=(a04-a16);
  a16=(a01*a18);
  a19=(a15*a00);
  a16=(a16-a19);
  a19=(a13*a03);
  a16=(a16+a19);
  a16=(a16*a05);
  a04=(a04+a16);
  a12=(a12+a04);
  a16=(2.*a02);
  a19=arg[2]? arg[2][2] : 0;
  a14=(a14*a19);
  a19=arg[2]? arg[2][0] : 0;
  a14=(a14+a19);
  a16=(a16*a14);
  a12=(a12+a16);
  if (res[0]!=0) res[0][0]=a12;
  a13=(a13*a06);
  a13=(a13+a04);
  if (res[0]!=0) res[0][1]=a13;
  a13=9.8100000000000005e+00;
  a04=arg[0]? arg[0][0] : 0;
  a12=cos(a04);
  a12=(a13*a12);
  a19=(a12*a19);
  a04=sin(a04);
  a13=(a13*a04);
  a04=arg[2]? arg[2][1] : 0;
  a04=(a13*a04);
  a19=(a19-a04);
  a04=(a01*a12);
  a16=(a13*a00);
  a04=(a04-a16);
  a04=(a04*a05);
  a19=(a19+a04);
  a13=(a01*a13);
  a12=(a12*a00);
  a13=(a13+a12);
  a13=(a13*a08);
  a19=(a19-a13);
  a08=arg[2]? arg[2][3] : 0;
  a08=(a02*a08);
  a12=100.;
  a02=(a12*a02);
  a02=tanh(a02);
  a05=arg[2]? arg[2][4] : 0;
  a02=(a02*a05);
  a08=(a08+a02);
  a19=(a19+a08);
  if (res[1]!=0) res[1][0]=a19;
  a04=(a04-a13);
  a13=arg[2]? arg[2][8] : 0;
  a13=(a03*a13);
  a12=(a12*a03);
  a12=tanh(a12);
  a03=arg[2]? arg[2][9] : 0;
  a12=(a12*a03);
  a13=(a13+a12);
  a04=(a04+a13);
  a13=(a18*a09);
  a12=(a15*a06);
  a13=(a13+a12);
  a10=(a10*a11);
  a13=(a13+a10);
  a01=(a01*a13);
  a18=(a18*a06);
  a15=(a15*a09);
  a18=(a18-a15);
  a17=(a17*a07);
  a18=(a18+a17);
  a00=(a00*a18);
  a01=(a01+a00);
  a04=(a04+a01);
  if (res[1]!=0) res[1][1]=a04;
  return 0;
}

CASADI_SYMBOL_EXPORT int momentum(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem){
  return casadi_f8(arg, res, iw, w, mem);
}

CASADI_SYMBOL_EXPORT int momentum_checkout(void) {
  return 0;
}

CASADI_SYMBOL_EXPORT void momentum_release(int mem) {
}

CASADI_SYMBOL_EXPORT void momentum_incref(void) {
}

CASADI_SYMBOL_EXPORT void momentum_decref(void) {
}

CASADI_SYMBOL_EXPORT casadi_int momentum_n_in(void) { return 3;}

CASADI_SYMBOL_EXPORT casadi_int momentum_n_out(void) { return 2;}

CASADI_SYMBOL_EXPORT casadi_real momentum_default_in(casadi_int i) {
  switch (i) {
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* momentum_name_in(casadi_int i) {
  switch (i) {
    case 0: return "q";
    case 1: return "qd";
    case 2: return "a_b";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const char* momentum_name_out(casadi_int i) {
  switch (i) {
    case 0: return "p";
    case 1: return "beta";
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* momentum_sparsity_in(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    case 2: return casadi_s2;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT const casadi_int* momentum_sparsity_out(casadi_int i) {
  switch (i) {
    case 0: return casadi_s0;
    case 1: return casadi_s0;
    default: return 0;
  }
}

CASADI_SYMBOL_EXPORT int momentum_work(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 3;
  if (sz_res) *sz_res = 2;
  if (sz_iw) *sz_iw = 0;
  if (sz_w) *sz_w = 0;
  return 0;
}

CASADI_SYMBOL_EXPORT int momentum_work_bytes(casadi_int *sz_arg, casadi_int* sz_res, casadi_int *sz_iw, casadi_int *sz_w) {
  if (sz_arg) *sz_arg = 3*sizeof(const casadi_real*);
  if (sz_res) *sz_res = 2*sizeof(casadi_real*);
  if (sz_iw) *sz_iw = 0*sizeof(casadi_int);
  if (sz_w) *sz_w = 0*sizeof(casadi_real);
  return 0;
}


