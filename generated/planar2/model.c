/* armguard generated model for robot 'planar2' (n = 2) -- DO NOT EDIT.
 * Made by `armguard derive planar2` (make derive) from planar2.toml.
 * input hash (sha256 of spec + derivation source): b64f739770f1fed09973374e39e3f171f39e0fd36944ba729ea3f02c05179b91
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
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21;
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
  a08=arg[2]? arg[2][1] : 0;
  a09=(a00+a08);
  a10=(a07*a09);
  a06=sin(a06);
  a11=arg[1]? arg[1][1] : 0;
  a12=(a05+a11);
  a13=casadi_sq(a12);
  a14=(a06*a13);
  a15=(a10-a14);
  a16=8.0000000000000004e-01;
  a17=(a16*a00);
  a17=(a17*a07);
  a17=(a17+a03);
  a03=(a07*a17);
  a18=-8.0000000000000004e-01;
  a00=(a18*a00);
  a00=(a00*a06);
  a01=(a01+a00);
  a00=(a01*a06);
  a03=(a03-a00);
  a08=(a16*a08);
  a03=(a03+a08);
  a08=(a18*a05);
  a08=(a08*a06);
  a00=(a07*a08);
  a19=(a16*a05);
  a19=(a19*a07);
  a05=(a05+a19);
  a19=(a05*a06);
  a00=(a00+a19);
  a19=(a11*a00);
  a03=(a03-a19);
  a00=(a00*a12);
  a03=(a03+a00);
  a00=(a16*a07);
  a19=(a00*a15);
  a18=(a18*a06);
  a20=(a07*a13);
  a21=(a09*a06);
  a20=(a20+a21);
  a21=(a18*a20);
  a19=(a19-a21);
  a19=(a03+a19);
  a15=(a15+a19);
  if (res[0]!=0) res[0][10]=a15;
  a15=(a16*a09);
  a03=(a03+a15);
  if (res[0]!=0) res[0][11]=a03;
  a05=(a07*a05);
  a08=(a08*a06);
  a05=(a05-a08);
  a08=(a16*a11);
  a05=(a05+a08);
  a03=(a12*a05);
  a07=(a07*a01);
  a17=(a17*a06);
  a07=(a07+a17);
  a05=(a11*a05);
  a12=(a12*a08);
  a05=(a05-a12);
  a07=(a07+a05);
  a03=(a03-a07);
  a14=(a14-a10);
  a18=(a18*a14);
  a00=(a00*a20);
  a18=(a18-a00);
  a18=(a03+a18);
  a18=(a18-a20);
  if (res[0]!=0) res[0][12]=a18;
  a16=(a16*a13);
  a03=(a03-a16);
  if (res[0]!=0) res[0][13]=a03;
  if (res[0]!=0) res[0][14]=a09;
  if (res[0]!=0) res[0][15]=a09;
  if (res[0]!=0) res[0][16]=a04;
  if (res[0]!=0) res[0][17]=a11;
  if (res[0]!=0) res[0][18]=a04;
  a02=(a02*a11);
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
  casadi_real a24, a25, a26, a27;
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
  a09=arg[3]? arg[3][1] : 0;
  a10=(a00+a09);
  a11=(a08*a10);
  a12=arg[1]? arg[1][1] : 0;
  a13=(a05+a12);
  a14=arg[2]? arg[2][1] : 0;
  a15=(a06+a14);
  a16=(a13*a15);
  a07=sin(a07);
  a17=(a16*a07);
  a18=(a11-a17);
  a19=8.0000000000000004e-01;
  a20=(a19*a00);
  a20=(a20*a08);
  a03=(a03+a20);
  a20=(a08*a03);
  a21=-8.0000000000000004e-01;
  a00=(a21*a00);
  a00=(a00*a07);
  a01=(a01+a00);
  a00=(a07*a01);
  a20=(a20-a00);
  a09=(a19*a09);
  a20=(a20+a09);
  a09=(a21*a05);
  a09=(a09*a07);
  a00=(a08*a09);
  a22=(a19*a05);
  a22=(a22*a08);
  a05=(a05+a22);
  a22=(a05*a07);
  a00=(a00+a22);
  a22=(a14*a00);
  a20=(a20-a22);
  a22=-5.0000000000000000e-01;
  a23=(a21*a06);
  a23=(a23*a07);
  a24=(a08*a23);
  a25=(a19*a06);
  a25=(a25*a08);
  a06=(a06+a25);
  a25=(a07*a06);
  a24=(a24+a25);
  a24=(a13*a24);
  a00=(a00*a15);
  a25=(a24-a00);
  a25=(a22*a25);
  a20=(a20+a25);
  a25=5.0000000000000000e-01;
  a00=(a25*a00);
  a20=(a20+a00);
  a24=(a25*a24);
  a20=(a20+a24);
  a24=(a19*a08);
  a00=(a24*a18);
  a26=(a08*a16);
  a27=(a07*a10);
  a26=(a26+a27);
  a27=(a21*a26);
  a27=(a27*a07);
  a00=(a00-a27);
  a00=(a20+a00);
  a18=(a18+a00);
  if (res[0]!=0) res[0][10]=a18;
  a18=(a19*a10);
  a20=(a20+a18);
  if (res[0]!=0) res[0][11]=a20;
  a06=(a08*a06);
  a23=(a07*a23);
  a06=(a06-a23);
  a23=(a19*a14);
  a06=(a06+a23);
  a06=(a13*a06);
  a20=(a25*a06);
  a05=(a08*a05);
  a09=(a09*a07);
  a05=(a05-a09);
  a12=(a19*a12);
  a05=(a05+a12);
  a15=(a05*a15);
  a25=(a25*a15);
  a20=(a20+a25);
  a08=(a08*a01);
  a03=(a07*a03);
  a08=(a08+a03);
  a05=(a14*a05);
  a13=(a13*a23);
  a05=(a05-a13);
  a08=(a08+a05);
  a15=(a15-a06);
  a22=(a22*a15);
  a08=(a08+a22);
  a20=(a20-a08);
  a17=(a17-a11);
  a21=(a21*a17);
  a21=(a21*a07);
  a24=(a24*a26);
  a21=(a21-a24);
  a21=(a20+a21);
  a21=(a21-a26);
  if (res[0]!=0) res[0][12]=a21;
  a19=(a19*a16);
  a20=(a20-a19);
  if (res[0]!=0) res[0][13]=a20;
  if (res[0]!=0) res[0][14]=a10;
  if (res[0]!=0) res[0][15]=a10;
  if (res[0]!=0) res[0][16]=a04;
  if (res[0]!=0) res[0][17]=a14;
  if (res[0]!=0) res[0][18]=a04;
  a02=(a02*a14);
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
  a6=-8.0000000000000004e-01;
  a1=sin(a1);
  a6=(a6*a1);
  a7=(a6*a1);
  a5=(a5-a7);
  a7=(a5+a4);
  a7=(a2+a7);
  a8=arg[1]? arg[1][5] : 0;
  a7=(a7*a8);
  a0=(a0+a7);
  a6=(a2*a6);
  a3=(a3*a1);
  a6=(a6+a3);
  a3=(a6+a1);
  a7=arg[1]? arg[1][6] : 0;
  a3=(a3*a7);
  a0=(a0-a3);
  a3=arg[1]? arg[1][7] : 0;
  a0=(a0+a3);
  if (res[0]!=0) res[0][0]=a0;
  a4=(a4+a5);
  a4=(a4*a8);
  a6=(a6*a7);
  a4=(a4-a6);
  a4=(a4+a3);
  if (res[0]!=0) res[0][1]=a4;
  a4=1.6000000000000001e+00;
  a2=(a2+a4);
  a2=(a2*a8);
  a1=(a1*a7);
  a2=(a2-a1);
  a2=(a2+a3);
  if (res[0]!=0) res[0][2]=a2;
  a4=(a4*a8);
  a4=(a4+a3);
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
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19, a20;
  a00=-5.0000000000000000e-01;
  a01=arg[0]? arg[0][1] : 0;
  a02=cos(a01);
  a03=-8.0000000000000004e-01;
  a01=sin(a01);
  a04=(a03*a01);
  a05=(a02*a04);
  a06=1.;
  a07=8.0000000000000004e-01;
  a08=(a07*a02);
  a06=(a06+a08);
  a09=(a06*a01);
  a05=(a05+a09);
  a09=arg[1]? arg[1][0] : 0;
  a10=arg[1]? arg[1][1] : 0;
  a11=(a09+a10);
  a05=(a05*a11);
  a12=(a03*a09);
  a12=(a12*a01);
  a13=(a02*a12);
  a14=(a07*a09);
  a14=(a14*a02);
  a09=(a09+a14);
  a14=(a09*a01);
  a13=(a13+a14);
  a14=(a05-a13);
  a14=(a00*a14);
  a15=5.0000000000000000e-01;
  a16=(a15*a13);
  a14=(a14+a16);
  a05=(a15*a05);
  a14=(a14+a05);
  a05=(a11*a01);
  a17=(a08*a05);
  a18=(a02*a11);
  a19=(a03*a18);
  a19=(a19*a01);
  a17=(a17+a19);
  a19=(a14-a17);
  a19=(a19-a05);
  a20=arg[2]? arg[2][5] : 0;
  a19=(a19*a20);
  a06=(a02*a06);
  a04=(a04*a01);
  a06=(a06-a04);
  a06=(a06*a11);
  a04=(a15*a06);
  a02=(a02*a09);
  a12=(a12*a01);
  a02=(a02-a12);
  a07=(a07*a10);
  a02=(a02+a07);
  a07=(a15*a02);
  a04=(a04+a07);
  a06=(a02-a06);
  a06=(a00*a06);
  a04=(a04-a06);
  a06=(a03*a05);
  a06=(a06*a01);
  a08=(a08*a18);
  a06=(a06-a08);
  a08=(a04+a06);
  a08=(a08-a18);
  a01=arg[2]? arg[2][6] : 0;
  a08=(a08*a01);
  a19=(a19+a08);
  if (res[0]!=0) res[0][0]=a19;
  a14=(a14*a20);
  a03=(a03*a11);
  a04=(a04+a03);
  a04=(a04*a01);
  a14=(a14+a04);
  if (res[0]!=0) res[0][1]=a14;
  a00=(a00*a13);
  a00=(a00+a16);
  a17=(a00-a17);
  a17=(a17-a05);
  a17=(a17*a20);
  a05=4.0000000000000002e-01;
  a05=(a05*a11);
  a07=(a07+a05);
  a02=(a02+a03);
  a15=(a15*a02);
  a07=(a07-a15);
  a06=(a06+a07);
  a06=(a06-a18);
  a06=(a06*a01);
  a17=(a17+a06);
  if (res[0]!=0) res[0][2]=a17;
  a00=(a00*a20);
  a07=(a07+a03);
  a07=(a07*a01);
  a00=(a00+a07);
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
  a1=(a1*a2);
  a4=(a4+a1);
  a1=arg[1]? arg[1][6] : 0;
  a4=(a4*a1);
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
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21;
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
  a08=arg[2]? arg[2][1] : 0;
  a09=(a00+a08);
  a10=(a07*a09);
  a06=sin(a06);
  a11=arg[1]? arg[1][1] : 0;
  a12=(a05+a11);
  a13=casadi_sq(a12);
  a14=(a06*a13);
  a15=(a10-a14);
  a16=8.0000000000000004e-01;
  a17=(a16*a00);
  a17=(a17*a07);
  a17=(a17+a03);
  a03=(a07*a17);
  a18=-8.0000000000000004e-01;
  a00=(a18*a00);
  a00=(a00*a06);
  a01=(a01+a00);
  a00=(a01*a06);
  a03=(a03-a00);
  a08=(a16*a08);
  a03=(a03+a08);
  a08=(a18*a05);
  a08=(a08*a06);
  a00=(a07*a08);
  a19=(a16*a05);
  a19=(a19*a07);
  a05=(a05+a19);
  a19=(a05*a06);
  a00=(a00+a19);
  a19=(a11*a00);
  a03=(a03-a19);
  a00=(a00*a12);
  a03=(a03+a00);
  a00=(a16*a07);
  a19=(a00*a15);
  a18=(a18*a06);
  a20=(a07*a13);
  a21=(a09*a06);
  a20=(a20+a21);
  a21=(a18*a20);
  a19=(a19-a21);
  a19=(a03+a19);
  a15=(a15+a19);
  a19=arg[3]? arg[3][5] : 0;
  a15=(a15*a19);
  a04=(a04+a15);
  a05=(a07*a05);
  a08=(a08*a06);
  a05=(a05-a08);
  a08=(a16*a11);
  a05=(a05+a08);
  a15=(a12*a05);
  a07=(a07*a01);
  a17=(a17*a06);
  a07=(a07+a17);
  a05=(a11*a05);
  a12=(a12*a08);
  a05=(a05-a12);
  a07=(a07+a05);
  a15=(a15-a07);
  a14=(a14-a10);
  a18=(a18*a14);
  a00=(a00*a20);
  a18=(a18-a00);
  a18=(a15+a18);
  a18=(a18-a20);
  a20=arg[3]? arg[3][6] : 0;
  a18=(a18*a20);
  a04=(a04+a18);
  a18=arg[3]? arg[3][7] : 0;
  a18=(a09*a18);
  a04=(a04+a18);
  if (res[0]!=0) res[0][0]=a04;
  a09=(a16*a09);
  a03=(a03+a09);
  a03=(a03*a19);
  a16=(a16*a13);
  a15=(a15-a16);
  a15=(a15*a20);
  a03=(a03+a15);
  a03=(a03+a18);
  a18=arg[3]? arg[3][8] : 0;
  a18=(a11*a18);
  a03=(a03+a18);
  a02=(a02*a11);
  a02=tanh(a02);
  a11=arg[3]? arg[3][9] : 0;
  a02=(a02*a11);
  a03=(a03+a02);
  if (res[0]!=0) res[0][1]=a03;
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
  casadi_real a48, a49, a50, a51, a52, a53, a54, a55, a56, a57, a58, a59;
  casadi_real a60;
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
  a23=arg[4]? arg[4][1] : 0;
  a24=arg[6]? arg[6][1] : 0;
  a25=arg[1]? arg[1][1] : 0;
  a26=arg[3]? arg[3][1] : 0;
  a27=(a25-a26);
  a27=(a24*a27);
  a27=(a23-a27);
  a28=(a04+a27);
  a29=(a22*a28);
  a30=(a02+a25);
  a31=arg[2]? arg[2][1] : 0;
  a32=(a21-a31);
  a32=(a24*a32);
  a32=(a26-a32);
  a33=(a12+a32);
  a34=(a30*a33);
  a35=sin(a21);
  a36=(a34*a35);
  a37=(a29-a36);
  a38=8.0000000000000004e-01;
  a39=(a38*a04);
  a39=(a39*a22);
  a07=(a07+a39);
  a39=(a22*a07);
  a40=-8.0000000000000004e-01;
  a41=(a40*a04);
  a41=(a41*a35);
  a14=(a14+a41);
  a41=(a35*a14);
  a39=(a39-a41);
  a27=(a38*a27);
  a39=(a39+a27);
  a27=(a40*a02);
  a27=(a27*a35);
  a41=(a22*a27);
  a42=(a38*a02);
  a42=(a42*a22);
  a42=(a02+a42);
  a43=(a42*a35);
  a41=(a41+a43);
  a43=(a32*a41);
  a39=(a39-a43);
  a43=-5.0000000000000000e-01;
  a44=(a40*a12);
  a44=(a44*a35);
  a45=(a22*a44);
  a46=(a38*a12);
  a46=(a46*a22);
  a46=(a12+a46);
  a47=(a35*a46);
  a45=(a45+a47);
  a45=(a30*a45);
  a41=(a41*a33);
  a47=(a45-a41);
  a47=(a43*a47);
  a39=(a39+a47);
  a47=5.0000000000000000e-01;
  a41=(a47*a41);
  a39=(a39+a41);
  a45=(a47*a45);
  a39=(a39+a45);
  a45=(a38*a22);
  a41=(a45*a37);
  a48=(a22*a34);
  a49=(a35*a28);
  a48=(a48+a49);
  a49=(a40*a48);
  a49=(a49*a35);
  a41=(a41-a49);
  a41=(a39+a41);
  a37=(a37+a41);
  a41=arg[5]? arg[5][5] : 0;
  a49=(a37*a41);
  a10=(a10+a49);
  a46=(a22*a46);
  a44=(a35*a44);
  a46=(a46-a44);
  a44=(a38*a32);
  a46=(a46+a44);
  a46=(a30*a46);
  a49=(a47*a46);
  a42=(a22*a42);
  a27=(a27*a35);
  a42=(a42-a27);
  a27=(a38*a25);
  a42=(a42+a27);
  a33=(a42*a33);
  a47=(a47*a33);
  a49=(a49+a47);
  a22=(a22*a14);
  a07=(a35*a07);
  a22=(a22+a07);
  a42=(a32*a42);
  a30=(a30*a44);
  a42=(a42-a30);
  a22=(a22+a42);
  a33=(a33-a46);
  a43=(a43*a33);
  a22=(a22+a43);
  a49=(a49-a22);
  a36=(a36-a29);
  a36=(a40*a36);
  a36=(a36*a35);
  a45=(a45*a48);
  a36=(a36-a45);
  a36=(a49+a36);
  a36=(a36-a48);
  a48=arg[5]? arg[5][6] : 0;
  a45=(a36*a48);
  a10=(a10+a45);
  a45=arg[5]? arg[5][7] : 0;
  a35=(a28*a45);
  a10=(a10+a35);
  a29=arg[7]? arg[7][0] : 0;
  a22=(a02-a12);
  a43=(a29*a22);
  a10=(a10-a43);
  a06=(a06+a21);
  a06=(a06+a02);
  a06=(a06+a25);
  a06=(a06+a11);
  a06=(a06+a31);
  a06=(a06+a03);
  a06=(a06+a26);
  a06=(a06+a00);
  a06=(a06+a23);
  a06=(a06+a09);
  a06=(a06+a13);
  a06=(a06+a16);
  a06=(a06+a17);
  a06=(a06+a20);
  a06=(a06+a41);
  a06=(a06+a48);
  a06=(a06+a45);
  a02=arg[5]? arg[5][8] : 0;
  a06=(a06+a02);
  a21=arg[5]? arg[5][9] : 0;
  a06=(a06+a21);
  a06=(a06+a01);
  a06=(a06+a24);
  a06=(a06+a29);
  a29=arg[7]? arg[7][1] : 0;
  a06=(a06+a29);
  a24=arg[8]? arg[8][0] : 0;
  a06=(a06+a24);
  a01=arg[8]? arg[8][1] : 0;
  a06=(a06+a01);
  a43=arg[8]? arg[8][2] : 0;
  a06=(a06+a43);
  a33=arg[8]? arg[8][3] : 0;
  a06=(a06+a33);
  a46=arg[8]? arg[8][4] : 0;
  a06=(a06+a46);
  a42=arg[8]? arg[8][5] : 0;
  a06=(a06+a42);
  a30=arg[8]? arg[8][6] : 0;
  a06=(a06+a30);
  a44=arg[8]? arg[8][7] : 0;
  a06=(a06+a44);
  a07=arg[8]? arg[8][8] : 0;
  a06=(a06+a07);
  a14=arg[8]? arg[8][9] : 0;
  a06=(a06+a14);
  a47=arg[9]? arg[9][0] : 0;
  a06=(a06+a47);
  a27=arg[10]? arg[10][0] : 0;
  a06=(a06+a27);
  a06=casadi_fabs(a06);
  a50=casadi_inf;
  a06=(a06<a50);
  a06=(!a06);
  a50=casadi_nan;
  a06=(a06?a50:0);
  a50=(a10+a06);
  if (res[0]!=0) res[0][0]=a50;
  a50=(a38*a28);
  a39=(a39+a50);
  a50=(a39*a41);
  a34=(a38*a34);
  a49=(a49-a34);
  a34=(a49*a48);
  a50=(a50+a34);
  a50=(a50+a35);
  a35=(a32*a02);
  a50=(a50+a35);
  a35=(a18*a32);
  a35=tanh(a35);
  a34=(a35*a21);
  a50=(a50+a34);
  a25=(a25-a32);
  a29=(a29*a25);
  a50=(a50-a29);
  a29=(a50+a06);
  if (res[0]!=0) res[0][1]=a29;
  a29=cos(a11);
  a29=(a05*a29);
  a29=(a00+a29);
  a34=(a00+a29);
  a34=(a34*a09);
  a51=casadi_sq(a03);
  a11=sin(a11);
  a05=(a05*a11);
  a11=(a51-a05);
  a11=(a11-a51);
  a11=(a11*a13);
  a34=(a34+a11);
  a11=(a00*a16);
  a34=(a34+a11);
  a11=(a03*a17);
  a34=(a34+a11);
  a11=(a18*a03);
  a11=tanh(a11);
  a11=(a11*a20);
  a34=(a34+a11);
  a11=cos(a31);
  a51=(a00+a23);
  a52=(a11*a51);
  a31=sin(a31);
  a53=(a03+a26);
  a54=casadi_sq(a53);
  a55=(a31*a54);
  a56=(a52-a55);
  a57=(a38*a00);
  a57=(a57*a11);
  a57=(a57+a29);
  a29=(a11*a57);
  a00=(a40*a00);
  a00=(a00*a31);
  a05=(a05+a00);
  a00=(a05*a31);
  a29=(a29-a00);
  a23=(a38*a23);
  a29=(a29+a23);
  a23=(a40*a03);
  a23=(a23*a31);
  a00=(a11*a23);
  a58=(a38*a03);
  a58=(a58*a11);
  a03=(a03+a58);
  a58=(a03*a31);
  a00=(a00+a58);
  a58=(a26*a00);
  a29=(a29-a58);
  a00=(a00*a53);
  a29=(a29+a00);
  a00=(a38*a11);
  a58=(a00*a56);
  a40=(a40*a31);
  a59=(a11*a54);
  a60=(a51*a31);
  a59=(a59+a60);
  a60=(a40*a59);
  a58=(a58-a60);
  a58=(a29+a58);
  a56=(a56+a58);
  a56=(a56*a41);
  a34=(a34+a56);
  a03=(a11*a03);
  a23=(a23*a31);
  a03=(a03-a23);
  a23=(a38*a26);
  a03=(a03+a23);
  a56=(a53*a03);
  a11=(a11*a05);
  a57=(a57*a31);
  a11=(a11+a57);
  a03=(a26*a03);
  a53=(a53*a23);
  a03=(a03-a53);
  a11=(a11+a03);
  a56=(a56-a11);
  a55=(a55-a52);
  a40=(a40*a55);
  a00=(a00*a59);
  a40=(a40-a00);
  a40=(a56+a40);
  a40=(a40-a59);
  a40=(a40*a48);
  a34=(a34+a40);
  a40=(a51*a45);
  a34=(a34+a40);
  a59=(a34+a06);
  if (res[1]!=0) res[1][0]=a59;
  a51=(a38*a51);
  a29=(a29+a51);
  a29=(a29*a41);
  a38=(a38*a54);
  a56=(a56-a38);
  a56=(a56*a48);
  a29=(a29+a56);
  a29=(a29+a40);
  a40=(a26*a02);
  a29=(a29+a40);
  a18=(a18*a26);
  a18=tanh(a18);
  a18=(a18*a21);
  a29=(a29+a18);
  a18=(a29+a06);
  if (res[1]!=0) res[1][1]=a18;
  a18=(a22+a06);
  if (res[2]!=0) res[2][0]=a18;
  a18=(a25+a06);
  if (res[2]!=0) res[2][1]=a18;
  a27=(a27*a47);
  a24=(a27*a24);
  a08=(a08*a22);
  a24=(a24*a08);
  a09=(a09-a24);
  a24=arg[11]? arg[11][0] : 0;
  a08=(a09<a24);
  a24=(a08?a24:0);
  a08=(!a08);
  a08=(a08?a09:0);
  a24=(a24+a08);
  a24=(a24+a06);
  if (res[3]!=0) res[3][0]=a24;
  a01=(a27*a01);
  a15=(a15*a22);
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
  a43=(a27*a43);
  a04=(a04*a22);
  a43=(a43*a04);
  a16=(a16-a43);
  a43=arg[11]? arg[11][2] : 0;
  a04=(a16<a43);
  a43=(a04?a43:0);
  a04=(!a04);
  a04=(a04?a16:0);
  a43=(a43+a04);
  a43=(a43+a06);
  if (res[3]!=0) res[3][2]=a43;
  a33=(a27*a33);
  a12=(a12*a22);
  a33=(a33*a12);
  a17=(a17-a33);
  a33=arg[11]? arg[11][3] : 0;
  a12=(a17<a33);
  a33=(a12?a33:0);
  a12=(!a12);
  a12=(a12?a17:0);
  a33=(a33+a12);
  a33=(a33+a06);
  if (res[3]!=0) res[3][3]=a33;
  a46=(a27*a46);
  a19=(a19*a22);
  a46=(a46*a19);
  a20=(a20-a46);
  a46=arg[11]? arg[11][4] : 0;
  a19=(a20<a46);
  a46=(a19?a46:0);
  a19=(!a19);
  a19=(a19?a20:0);
  a46=(a46+a19);
  a46=(a46+a06);
  if (res[3]!=0) res[3][4]=a46;
  a42=(a27*a42);
  a37=(a37*a22);
  a39=(a39*a25);
  a37=(a37+a39);
  a42=(a42*a37);
  a41=(a41-a42);
  a42=arg[11]? arg[11][5] : 0;
  a37=(a41<a42);
  a42=(a37?a42:0);
  a37=(!a37);
  a37=(a37?a41:0);
  a42=(a42+a37);
  a42=(a42+a06);
  if (res[3]!=0) res[3][5]=a42;
  a30=(a27*a30);
  a36=(a36*a22);
  a49=(a49*a25);
  a36=(a36+a49);
  a30=(a30*a36);
  a48=(a48-a30);
  a30=arg[11]? arg[11][6] : 0;
  a36=(a48<a30);
  a30=(a36?a30:0);
  a36=(!a36);
  a36=(a36?a48:0);
  a30=(a30+a36);
  a30=(a30+a06);
  if (res[3]!=0) res[3][6]=a30;
  a44=(a27*a44);
  a22=(a28*a22);
  a28=(a28*a25);
  a22=(a22+a28);
  a44=(a44*a22);
  a45=(a45-a44);
  a44=arg[11]? arg[11][7] : 0;
  a22=(a45<a44);
  a44=(a22?a44:0);
  a22=(!a22);
  a22=(a22?a45:0);
  a44=(a44+a22);
  a44=(a44+a06);
  if (res[3]!=0) res[3][7]=a44;
  a07=(a27*a07);
  a32=(a32*a25);
  a07=(a07*a32);
  a02=(a02-a07);
  a07=arg[11]? arg[11][8] : 0;
  a32=(a02<a07);
  a07=(a32?a07:0);
  a32=(!a32);
  a32=(a32?a02:0);
  a07=(a07+a32);
  a07=(a07+a06);
  if (res[3]!=0) res[3][8]=a07;
  a27=(a27*a14);
  a35=(a35*a25);
  a27=(a27*a35);
  a21=(a21-a27);
  a27=arg[11]? arg[11][9] : 0;
  a35=(a21<a27);
  a27=(a35?a27:0);
  a35=(!a35);
  a35=(a35?a21:0);
  a27=(a27+a35);
  a27=(a27+a06);
  if (res[3]!=0) res[3][9]=a27;
  a34=(a10-a34);
  a34=(a34+a06);
  if (res[4]!=0) res[4][0]=a34;
  a29=(a50-a29);
  a29=(a29+a06);
  if (res[4]!=0) res[4][1]=a29;
  a29=arg[12]? arg[12][0] : 0;
  a34=(a29<a10);
  a27=(a34?a29:0);
  a34=(!a34);
  a29=(-a29);
  a35=(a10<a29);
  a29=(a35?a29:0);
  a35=(!a35);
  a35=(a35?a10:0);
  a29=(a29+a35);
  a34=(a34?a29:0);
  a27=(a27+a34);
  a27=(a27+a06);
  if (res[5]!=0) res[5][0]=a27;
  a27=arg[12]? arg[12][1] : 0;
  a34=(a27<a50);
  a29=(a34?a27:0);
  a34=(!a34);
  a27=(-a27);
  a35=(a50<a27);
  a27=(a35?a27:0);
  a35=(!a35);
  a35=(a35?a50:0);
  a27=(a27+a35);
  a34=(a34?a27:0);
  a29=(a29+a34);
  a29=(a29+a06);
  if (res[5]!=0) res[5][1]=a29;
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
  casadi_real a36, a37, a38, a39, a40, a41, a42, a43, a44, a45, a46, a47;
  casadi_real a48;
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
  a23=arg[4]? arg[4][1] : 0;
  a24=arg[6]? arg[6][1] : 0;
  a25=arg[0]? arg[0][1] : 0;
  a26=(a25-a21);
  a26=(a24*a26);
  a26=(a23-a26);
  a27=arg[7]? arg[7][1] : 0;
  a28=arg[1]? arg[1][1] : 0;
  a29=arg[3]? arg[3][1] : 0;
  a30=(a28-a29);
  a30=(a27*a30);
  a26=(a26-a30);
  a30=(a04+a26);
  a31=(a22*a30);
  a32=sin(a21);
  a33=(a07+a29);
  a34=casadi_sq(a33);
  a35=(a32*a34);
  a36=(a31-a35);
  a37=8.0000000000000004e-01;
  a38=(a37*a04);
  a38=(a38*a22);
  a38=(a38+a10);
  a10=(a22*a38);
  a39=-8.0000000000000004e-01;
  a04=(a39*a04);
  a04=(a04*a32);
  a04=(a08+a04);
  a40=(a04*a32);
  a10=(a10-a40);
  a26=(a37*a26);
  a10=(a10+a26);
  a26=(a39*a07);
  a26=(a26*a32);
  a40=(a22*a26);
  a41=(a37*a07);
  a41=(a41*a22);
  a41=(a07+a41);
  a42=(a41*a32);
  a40=(a40+a42);
  a42=(a29*a40);
  a10=(a10-a42);
  a40=(a40*a33);
  a10=(a10+a40);
  a43=(a37*a22);
  a44=(a43*a36);
  a45=(a39*a32);
  a46=(a22*a34);
  a47=(a30*a32);
  a47=(a46+a47);
  a48=(a45*a47);
  a44=(a44-a48);
  a44=(a10+a44);
  a36=(a36+a44);
  a44=arg[5]? arg[5][5] : 0;
  a36=(a36*a44);
  a11=(a11+a36);
  a41=(a22*a41);
  a26=(a26*a32);
  a41=(a41-a26);
  a26=(a37*a29);
  a41=(a41+a26);
  a36=(a33*a41);
  a04=(a22*a04);
  a38=(a38*a32);
  a04=(a04+a38);
  a41=(a29*a41);
  a33=(a33*a26);
  a41=(a41-a33);
  a04=(a04+a41);
  a04=(a36-a04);
  a31=(a35-a31);
  a31=(a45*a31);
  a33=(a43*a47);
  a31=(a31-a33);
  a31=(a04+a31);
  a31=(a31-a47);
  a47=arg[5]? arg[5][6] : 0;
  a31=(a31*a47);
  a11=(a11+a31);
  a31=arg[5]? arg[5][7] : 0;
  a33=(a30*a31);
  a11=(a11+a33);
  a02=(a02+a25);
  a02=(a02+a06);
  a02=(a02+a28);
  a02=(a02+a03);
  a02=(a02+a21);
  a02=(a02+a07);
  a02=(a02+a29);
  a02=(a02+a00);
  a02=(a02+a23);
  a02=(a02+a12);
  a02=(a02+a13);
  a02=(a02+a15);
  a02=(a02+a16);
  a02=(a02+a20);
  a02=(a02+a44);
  a02=(a02+a47);
  a02=(a02+a31);
  a20=arg[5]? arg[5][8] : 0;
  a02=(a02+a20);
  a16=arg[5]? arg[5][9] : 0;
  a02=(a02+a16);
  a02=(a02+a01);
  a02=(a02+a24);
  a02=(a02+a05);
  a02=(a02+a27);
  a02=casadi_fabs(a02);
  a27=casadi_inf;
  a02=(a02<a27);
  a02=(!a02);
  a27=casadi_nan;
  a02=(a02?a27:0);
  a11=(a11+a02);
  if (res[0]!=0) res[0][0]=a11;
  a30=(a37*a30);
  a10=(a10+a30);
  a10=(a10*a44);
  a34=(a37*a34);
  a04=(a04-a34);
  a04=(a04*a47);
  a10=(a10+a04);
  a10=(a10+a33);
  a20=(a29*a20);
  a10=(a10+a20);
  a18=(a18*a29);
  a18=tanh(a18);
  a18=(a18*a16);
  a10=(a10+a18);
  a10=(a10+a02);
  if (res[0]!=0) res[0][1]=a10;
  a09=(a00+a09);
  a10=(a00+a09);
  a10=(a10*a12);
  a10=(a10+a14);
  a15=(a00*a15);
  a10=(a10+a15);
  a10=(a10+a17);
  a10=(a10+a19);
  a19=(a00+a23);
  a17=(a22*a19);
  a15=(a17-a35);
  a14=(a37*a00);
  a14=(a14*a22);
  a14=(a14+a09);
  a09=(a22*a14);
  a39=(a39*a00);
  a39=(a39*a32);
  a08=(a08+a39);
  a39=(a08*a32);
  a09=(a09-a39);
  a23=(a37*a23);
  a09=(a09+a23);
  a09=(a09-a42);
  a09=(a09+a40);
  a40=(a43*a15);
  a42=(a19*a32);
  a46=(a46+a42);
  a42=(a45*a46);
  a40=(a40-a42);
  a40=(a09+a40);
  a15=(a15+a40);
  a15=(a15*a44);
  a10=(a10+a15);
  a22=(a22*a08);
  a14=(a14*a32);
  a22=(a22+a14);
  a22=(a22+a41);
  a36=(a36-a22);
  a35=(a35-a17);
  a45=(a45*a35);
  a43=(a43*a46);
  a45=(a45-a43);
  a45=(a36+a45);
  a45=(a45-a46);
  a45=(a45*a47);
  a10=(a10+a45);
  a31=(a19*a31);
  a10=(a10+a31);
  a10=(a10+a02);
  if (res[1]!=0) res[1][0]=a10;
  a37=(a37*a19);
  a09=(a09+a37);
  a09=(a09*a44);
  a36=(a36-a34);
  a36=(a36*a47);
  a09=(a09+a36);
  a09=(a09+a31);
  a09=(a09+a20);
  a09=(a09+a18);
  a09=(a09+a02);
  if (res[1]!=0) res[1][1]=a09;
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
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  casadi_real a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34, a35;
  casadi_real a36;
  a00=arg[1]? arg[1][0] : 0;
  a01=9.8100000000000005e+00;
  a02=arg[0]? arg[0][0] : 0;
  a03=cos(a02);
  a04=(a01*a03);
  a05=(a00+a04);
  a06=(a00+a05);
  a07=arg[2]? arg[2][0] : 0;
  a06=(a06*a07);
  a02=sin(a02);
  a08=(a01*a02);
  a09=arg[2]? arg[2][1] : 0;
  a10=(a08*a09);
  a06=(a06-a10);
  a11=arg[2]? arg[2][2] : 0;
  a11=(a00*a11);
  a06=(a06+a11);
  a11=arg[0]? arg[0][1] : 0;
  a12=cos(a11);
  a13=arg[1]? arg[1][1] : 0;
  a14=(a00+a13);
  a15=(a12*a14);
  a16=8.0000000000000004e-01;
  a17=(a16*a00);
  a18=(a17*a12);
  a05=(a18+a05);
  a19=(a12*a05);
  a20=-8.0000000000000004e-01;
  a21=(a20*a00);
  a11=sin(a11);
  a22=(a21*a11);
  a23=(a08+a22);
  a24=(a23*a11);
  a19=(a19-a24);
  a24=(a16*a13);
  a19=(a19+a24);
  a25=(a16*a12);
  a26=(a25*a15);
  a27=(a20*a11);
  a28=(a14*a11);
  a29=(a27*a28);
  a26=(a26-a29);
  a26=(a19+a26);
  a26=(a15+a26);
  a29=arg[2]? arg[2][5] : 0;
  a26=(a26*a29);
  a06=(a06+a26);
  a26=(a12*a23);
  a30=(a05*a11);
  a26=(a26+a30);
  a30=(a27*a15);
  a31=(a25*a28);
  a30=(a30+a31);
  a30=(a26+a30);
  a30=(a30+a28);
  a31=arg[2]? arg[2][6] : 0;
  a30=(a30*a31);
  a06=(a06-a30);
  a30=arg[2]? arg[2][7] : 0;
  a30=(a14*a30);
  a06=(a06+a30);
  a32=(a04*a07);
  a10=(a32-a10);
  a33=(a12*a04);
  a34=(a08*a11);
  a33=(a33-a34);
  a34=(a33*a29);
  a10=(a10+a34);
  a35=(a12*a08);
  a36=(a04*a11);
  a35=(a35+a36);
  a36=(a35*a31);
  a10=(a10-a36);
  a06=(a06-a10);
  if (res[0]!=0) res[0][0]=a06;
  a06=(a16*a14);
  a19=(a19+a06);
  a19=(a19*a29);
  a26=(a26*a31);
  a19=(a19-a26);
  a19=(a19+a30);
  a34=(a34-a36);
  a19=(a19-a34);
  if (res[0]!=0) res[0][1]=a19;
  a19=casadi_sq(a00);
  a34=(a19-a08);
  a34=(a34-a19);
  a34=(a34*a09);
  a32=(a32+a34);
  a34=arg[2]? arg[2][3] : 0;
  a34=(a00*a34);
  a32=(a32+a34);
  a34=100.;
  a19=(a34*a00);
  a19=tanh(a19);
  a36=arg[2]? arg[2][4] : 0;
  a19=(a19*a36);
  a32=(a32+a19);
  a19=(a12*a22);
  a18=(a00+a18);
  a36=(a18*a11);
  a19=(a19+a36);
  a36=(a13*a19);
  a33=(a33-a36);
  a19=(a19*a14);
  a33=(a33+a19);
  a19=casadi_sq(a14);
  a36=(a11*a19);
  a30=(a25*a36);
  a26=(a12*a19);
  a06=(a27*a26);
  a30=(a30+a06);
  a30=(a33-a30);
  a30=(a30-a36);
  a30=(a30*a29);
  a32=(a32+a30);
  a18=(a12*a18);
  a22=(a22*a11);
  a18=(a18-a22);
  a18=(a18+a24);
  a22=(a14*a18);
  a18=(a13*a18);
  a24=(a14*a24);
  a18=(a18-a24);
  a35=(a35+a18);
  a22=(a22-a35);
  a36=(a27*a36);
  a35=(a25*a26);
  a36=(a36-a35);
  a36=(a22+a36);
  a36=(a36-a26);
  a36=(a36*a31);
  a32=(a32+a36);
  a02=(a02*a00);
  a02=(a01*a02);
  a07=(a07*a02);
  a03=(a03*a00);
  a01=(a01*a03);
  a09=(a09*a01);
  a07=(a07+a09);
  a09=(a11*a13);
  a03=(a04*a09);
  a00=(a12*a02);
  a03=(a03+a00);
  a00=(a11*a01);
  a36=(a12*a13);
  a26=(a08*a36);
  a00=(a00+a26);
  a03=(a03+a00);
  a03=(a29*a03);
  a00=(a07+a03);
  a26=(a12*a01);
  a08=(a08*a09);
  a26=(a26-a08);
  a04=(a04*a36);
  a08=(a11*a02);
  a04=(a04-a08);
  a26=(a26+a04);
  a26=(a31*a26);
  a00=(a00+a26);
  a04=(a14*a09);
  a08=(a05*a09);
  a17=(a17*a09);
  a17=(a17+a02);
  a02=(a12*a17);
  a08=(a08+a02);
  a21=(a21*a36);
  a01=(a01+a21);
  a21=(a11*a01);
  a02=(a23*a36);
  a21=(a21+a02);
  a08=(a08+a21);
  a21=(a16*a09);
  a02=(a15*a21);
  a35=(a25*a04);
  a02=(a02+a35);
  a20=(a20*a36);
  a35=(a28*a20);
  a14=(a14*a36);
  a18=(a27*a14);
  a35=(a35+a18);
  a02=(a02+a35);
  a02=(a08+a02);
  a02=(a04+a02);
  a02=(a29*a02);
  a07=(a07+a02);
  a12=(a12*a01);
  a23=(a23*a09);
  a12=(a12-a23);
  a05=(a05*a36);
  a11=(a11*a17);
  a05=(a05-a11);
  a12=(a12+a05);
  a15=(a15*a20);
  a27=(a27*a04);
  a15=(a15-a27);
  a25=(a25*a14);
  a28=(a28*a21);
  a25=(a25-a28);
  a15=(a15+a25);
  a15=(a12+a15);
  a15=(a15+a14);
  a15=(a31*a15);
  a07=(a07+a15);
  a00=(a00-a07);
  a32=(a32-a00);
  if (res[1]!=0) res[1][0]=a32;
  a33=(a33*a29);
  a16=(a16*a19);
  a22=(a22-a16);
  a22=(a22*a31);
  a33=(a33+a22);
  a22=arg[2]? arg[2][8] : 0;
  a22=(a13*a22);
  a33=(a33+a22);
  a34=(a34*a13);
  a34=tanh(a34);
  a13=arg[2]? arg[2][9] : 0;
  a34=(a34*a13);
  a33=(a33+a34);
  a03=(a03+a26);
  a29=(a29*a08);
  a31=(a31*a12);
  a29=(a29+a31);
  a03=(a03-a29);
  a33=(a33-a03);
  if (res[1]!=0) res[1][1]=a33;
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


