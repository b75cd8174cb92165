/* armguard generated model for robot 'arm3' (n = 3) -- DO NOT EDIT.
 * Made by `armguard derive arm3` (make derive) from arm3.toml.
 * input hash (sha256 of spec + derivation source): 761c77df911cfcf1a7dee1eb8c75b9f6aaf38629859c35e6d20c12d4ff47a6a8
 * spec sha256: 1f8935139a047dda82fd9497dfea1dcf87a31ef999bd8e8ec22f31f8f7e4f849
 * Convention: CasADi calling convention, f(const double** arg, double** res, long long* iw,
 * double* w, int mem); matrices dense column-major; units SI (rad, rad/s, N m).
 * Argument order:
 *   regressor(q[3x1], qd[3x1], qdd[3x1]) -> (Y[3x21])
 *   regressor_sl(q[3x1], qd[3x1], qr_d[3x1], qr_dd[3x1]) -> (Y[3x21])
 *   H(q[3x1], a_b[21x1]) -> (H[3x3])
 *   C(q[3x1], qd[3x1], a_b[21x1]) -> (C[3x3])
 *   G(q[3x1], a_b[21x1]) -> (G[3x1])
 *   inverse_dynamics(q[3x1], qd[3x1], qdd[3x1], a_b[21x1]) -> (tau[3x1])
 *   adaptive_step(q[3x1], qd[3x1], q_des[3x1], qd_des[3x1], qdd_des[3x1], a_hat[21x1], lam[3x1], kd[3x1], gamma_inv[21x1], dt[1x1], adapt[1x1], a_min[21x1], tau_max[3x1]) -> (tau_a[3x1], tau_d[3x1], s[3x1], a_next[21x1], eps[3x1], tau_cmd[3x1])
 *   pdff_step(q[3x1], qd[3x1], q_des[3x1], qd_des[3x1], qdd_des[3x1], a_bar[21x1], kp[3x1], kd[3x1]) -> (tau_a[3x1], tau_d[3x1])
 *   momentum(q[3x1], qd[3x1], a_b[21x1]) -> (p[3x1], beta[3x1])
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

static const casadi_int casadi_s0[3] = {3, 1, 1};
static const casadi_int casadi_s1[3] = {3, 21, 1};
static const casadi_int casadi_s2[3] = {21, 1, 1};
static const casadi_int casadi_s3[3] = {3, 3, 1};
static const casadi_int casadi_s4[3] = {1, 1, 1};

/* regressor:(q[3],qd[3],qdd[3])->(Y[3x21]) */
static int casadi_f0(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  casadi_real a24, a25, a26, a27, a28, a29, a30, a31, a32, a33;
  a00=arg[2]? arg[2][0] : 0;
  if (res[0]!=0) res[0][0]=a00;
  a01=0.;
  if (res[0]!=0) res[0][1]=a01;
  if (res[0]!=0) res[0][2]=a01;
  a02=arg[1]? arg[1][0] : 0;
  if (res[0]!=0) res[0][3]=a02;
  if (res[0]!=0) res[0][4]=a01;
  if (res[0]!=0) res[0][5]=a01;
  a03=100.;
  a04=(a03*a02);
  a04=tanh(a04);
  if (res[0]!=0) res[0][6]=a04;
  if (res[0]!=0) res[0][7]=a01;
  if (res[0]!=0) res[0][8]=a01;
  a04=arg[0]? arg[0][1] : 0;
  a05=sin(a04);
  a04=cos(a04);
  a06=(a02*a04);
  a07=4.5000000000000001e-01;
  a08=arg[1]? arg[1][1] : 0;
  a09=(a07*a08);
  a10=(a06*a09);
  a11=-4.5000000000000001e-01;
  a12=(a11*a00);
  a12=(a12*a05);
  a12=(a10-a12);
  a10=(a10+a12);
  a13=(a05*a10);
  a14=(a11*a05);
  a15=(a08*a06);
  a16=(a00*a05);
  a17=(a16+a15);
  a18=(a15+a17);
  a19=(a14*a18);
  a13=(a13-a19);
  if (res[0]!=0) res[0][9]=a13;
  a13=arg[2]? arg[2][1] : 0;
  a19=(a07*a13);
  a20=9.8100000000000005e+00;
  a21=(a20*a05);
  a19=(a19-a21);
  a11=(a11*a02);
  a11=(a11*a05);
  a21=(a06*a11);
  a21=(a19+a21);
  a02=(a02*a05);
  a22=(a06*a02);
  a23=(a13-a22);
  a24=(a07*a23);
  a21=(a21+a24);
  if (res[0]!=0) res[0][10]=a21;
  if (res[0]!=0) res[0][11]=a01;
  a10=(a04*a10);
  a00=(a00*a04);
  a21=(a08*a02);
  a24=(a00-a21);
  a25=(a24-a21);
  a26=(a14*a25);
  a10=(a10-a26);
  if (res[0]!=0) res[0][12]=a10;
  a10=(a08*a09);
  a26=(a02*a11);
  a10=(a10-a26);
  a20=(a20*a04);
  a10=(a10-a20);
  a26=casadi_sq(a08);
  a27=casadi_sq(a06);
  a28=(a26+a27);
  a28=(a07*a28);
  a10=(a10-a28);
  if (res[0]!=0) res[0][13]=a10;
  if (res[0]!=0) res[0][14]=a01;
  a10=(a24*a04);
  a15=(a05*a15);
  a10=(a10-a15);
  if (res[0]!=0) res[0][15]=a10;
  if (res[0]!=0) res[0][16]=a22;
  if (res[0]!=0) res[0][17]=a01;
  a25=(a05*a25);
  a18=(a04*a18);
  a25=(a25+a18);
  a25=(-a25);
  if (res[0]!=0) res[0][18]=a25;
  a25=casadi_sq(a02);
  a18=(a27-a25);
  if (res[0]!=0) res[0][19]=a18;
  if (res[0]!=0) res[0][20]=a01;
  a23=(a04*a23);
  a27=(a26-a27);
  a27=(a05*a27);
  a23=(a23-a27);
  if (res[0]!=0) res[0][21]=a23;
  if (res[0]!=0) res[0][22]=a00;
  if (res[0]!=0) res[0][23]=a01;
  a25=(a25-a26);
  a25=(a04*a25);
  a22=(a13+a22);
  a22=(a05*a22);
  a25=(a25-a22);
  if (res[0]!=0) res[0][24]=a25;
  a16=(-a16);
  if (res[0]!=0) res[0][25]=a16;
  if (res[0]!=0) res[0][26]=a01;
  a21=(a21*a04);
  a15=(a15-a21);
  if (res[0]!=0) res[0][27]=a15;
  if (res[0]!=0) res[0][28]=a13;
  if (res[0]!=0) res[0][29]=a01;
  if (res[0]!=0) res[0][30]=a01;
  if (res[0]!=0) res[0][31]=a08;
  if (res[0]!=0) res[0][32]=a01;
  if (res[0]!=0) res[0][33]=a01;
  a15=(a03*a08);
  a15=tanh(a15);
  if (res[0]!=0) res[0][34]=a15;
  if (res[0]!=0) res[0][35]=a01;
  a15=4.7999999999999998e-01;
  a21=(a15*a04);
  a16=arg[0]? arg[0][2] : 0;
  a25=sin(a16);
  a21=(a21*a25);
  a22=-4.7999999999999998e-01;
  a26=(a22*a05);
  a16=cos(a16);
  a26=(a26*a16);
  a21=(a21-a26);
  a21=(a21-a14);
  a14=(a06*a16);
  a26=(a02*a25);
  a14=(a14-a26);
  a26=arg[1]? arg[1][2] : 0;
  a00=(a08+a26);
  a23=(a14*a00);
  a27=(a26*a14);
  a18=(a16*a17);
  a10=(a24*a25);
  a18=(a18+a10);
  a27=(a27+a18);
  a18=(a23+a27);
  a18=(a21*a18);
  a10=(a15*a06);
  a10=(a10*a25);
  a28=(a22*a02);
  a28=(a28*a16);
  a10=(a10-a28);
  a10=(a10-a11);
  a11=(a10*a00);
  a02=(a02*a16);
  a06=(a06*a25);
  a02=(a02+a06);
  a06=(a15*a08);
  a06=(a06*a16);
  a09=(a09+a06);
  a06=(a16*a09);
  a08=(a22*a08);
  a08=(a08*a25);
  a28=(a25*a08);
  a06=(a06-a28);
  a28=(a15*a26);
  a06=(a06+a28);
  a29=(a02*a06);
  a30=(a11-a29);
  a29=(a29-a11);
  a30=(a30+a29);
  a29=(a16*a04);
  a11=(a05*a25);
  a29=(a29-a11);
  a30=(a30*a29);
  a18=(a18+a30);
  a30=(a14*a06);
  a08=(a16*a08);
  a09=(a25*a09);
  a08=(a08+a09);
  a09=(a02*a08);
  a11=(a30+a09);
  a31=(a15*a24);
  a31=(a31*a25);
  a32=(a22*a16);
  a32=(a32*a17);
  a31=(a31-a32);
  a12=(a12+a31);
  a31=(a14*a28);
  a12=(a12+a31);
  a11=(a11+a12);
  a05=(a05*a16);
  a04=(a04*a25);
  a05=(a05+a04);
  a11=(a11*a05);
  a18=(a18+a11);
  if (res[0]!=0) res[0][36]=a18;
  a18=(a15*a13);
  a18=(a18*a16);
  a19=(a19+a18);
  a18=(a16*a19);
  a11=(a22*a13);
  a11=(a11*a25);
  a20=(a20+a11);
  a11=(a25*a20);
  a18=(a18-a11);
  a11=arg[2]? arg[2][2] : 0;
  a04=(a15*a11);
  a18=(a18+a04);
  a04=(a26*a08);
  a18=(a18-a04);
  a08=(a08*a00);
  a04=(a14*a10);
  a08=(a08-a04);
  a18=(a18+a08);
  a08=casadi_sq(a02);
  a04=casadi_sq(a00);
  a31=(a08+a04);
  a22=(a22*a25);
  a32=(a22*a16);
  a33=(a15*a16);
  a07=(a07+a33);
  a33=(a07*a25);
  a32=(a32+a33);
  a31=(a31*a32);
  a31=(a18-a31);
  a07=(a07*a16);
  a22=(a22*a25);
  a07=(a07-a22);
  a13=(a13+a11);
  a11=(a14*a02);
  a22=(a13-a11);
  a33=(a07*a22);
  a31=(a31+a33);
  if (res[0]!=0) res[0][37]=a31;
  a31=(a15*a22);
  a18=(a18+a31);
  if (res[0]!=0) res[0][38]=a18;
  a24=(a16*a24);
  a17=(a17*a25);
  a24=(a24-a17);
  a17=(a26*a02);
  a24=(a24-a17);
  a17=(a02*a00);
  a18=(a24-a17);
  a21=(a21*a18);
  a09=(a09+a30);
  a12=(a12+a09);
  a12=(a12*a29);
  a21=(a21+a12);
  if (res[0]!=0) res[0][39]=a21;
  a02=(a02*a10);
  a10=(a00*a06);
  a02=(a02+a10);
  a16=(a16*a20);
  a25=(a25*a19);
  a16=(a16+a25);
  a06=(a26*a06);
  a00=(a00*a28);
  a06=(a06-a00);
  a16=(a16+a06);
  a02=(a02-a16);
  a16=(a11+a13);
  a32=(a32*a16);
  a32=(a02-a32);
  a14=casadi_sq(a14);
  a16=(a14+a04);
  a07=(a16*a07);
  a32=(a32-a07);
  if (res[0]!=0) res[0][40]=a32;
  a15=(a15*a16);
  a02=(a02-a15);
  if (res[0]!=0) res[0][41]=a02;
  a02=(a24*a29);
  a15=(a23*a05);
  a02=(a02-a15);
  if (res[0]!=0) res[0][42]=a02;
  if (res[0]!=0) res[0][43]=a11;
  if (res[0]!=0) res[0][44]=a11;
  a18=(a18*a05);
  a02=(a27+a23);
  a02=(a02*a29);
  a18=(a18+a02);
  a18=(-a18);
  if (res[0]!=0) res[0][45]=a18;
  a18=(a14-a08);
  if (res[0]!=0) res[0][46]=a18;
  if (res[0]!=0) res[0][47]=a18;
  a22=(a22*a29);
  a14=(a04-a14);
  a14=(a14*a05);
  a22=(a22-a14);
  if (res[0]!=0) res[0][48]=a22;
  a24=(a24+a17);
  if (res[0]!=0) res[0][49]=a24;
  if (res[0]!=0) res[0][50]=a24;
  a08=(a08-a04);
  a08=(a08*a29);
  a11=(a13+a11);
  a11=(a11*a05);
  a08=(a08-a11);
  if (res[0]!=0) res[0][51]=a08;
  a23=(a23-a27);
  if (res[0]!=0) res[0][52]=a23;
  if (res[0]!=0) res[0][53]=a23;
  a17=(a17*a29);
  a15=(a15-a17);
  if (res[0]!=0) res[0][54]=a15;
  if (res[0]!=0) res[0][55]=a13;
  if (res[0]!=0) res[0][56]=a13;
  if (res[0]!=0) res[0][57]=a01;
  if (res[0]!=0) res[0][58]=a01;
  if (res[0]!=0) res[0][59]=a26;
  if (res[0]!=0) res[0][60]=a01;
  if (res[0]!=0) res[0][61]=a01;
  a03=(a03*a26);
  a03=tanh(a03);
  if (res[0]!=0) res[0][62]=a03;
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

/* regressor_sl:(q[3],qd[3],qr_d[3],qr_dd[3])->(Y[3x21]) */
static int casadi_f1(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  casadi_real a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34, a35;
  casadi_real a36, a37, a38, a39, a40, a41, a42, a43, a44, a45, a46, a47;
  casadi_real a48, a49;
  a00=arg[3]? arg[3][0] : 0;
  if (res[0]!=0) res[0][0]=a00;
  a01=0.;
  if (res[0]!=0) res[0][1]=a01;
  if (res[0]!=0) res[0][2]=a01;
  a02=arg[2]? arg[2][0] : 0;
  if (res[0]!=0) res[0][3]=a02;
  if (res[0]!=0) res[0][4]=a01;
  if (res[0]!=0) res[0][5]=a01;
  a03=100.;
  a04=(a03*a02);
  a04=tanh(a04);
  if (res[0]!=0) res[0][6]=a04;
  if (res[0]!=0) res[0][7]=a01;
  if (res[0]!=0) res[0][8]=a01;
  a04=arg[0]? arg[0][1] : 0;
  a05=sin(a04);
  a06=5.0000000000000000e-01;
  a07=4.5000000000000001e-01;
  a08=arg[1]? arg[1][1] : 0;
  a09=(a07*a08);
  a04=cos(a04);
  a10=(a02*a04);
  a11=(a09*a10);
  a12=(a06*a11);
  a13=arg[1]? arg[1][0] : 0;
  a14=(a13*a04);
  a15=arg[2]? arg[2][1] : 0;
  a16=(a07*a15);
  a17=(a14*a16);
  a18=(a06*a17);
  a19=(a12+a18);
  a20=-4.5000000000000001e-01;
  a21=(a20*a00);
  a21=(a21*a05);
  a21=(a17-a21);
  a22=-5.0000000000000000e-01;
  a17=(a17-a11);
  a17=(a22*a17);
  a17=(a21+a17);
  a19=(a19+a17);
  a19=(a05*a19);
  a11=(a20*a13);
  a11=(a11*a05);
  a23=(a15*a11);
  a24=(a02*a05);
  a25=(a09*a24);
  a25=(a23+a25);
  a02=(a20*a02);
  a02=(a02*a05);
  a26=(a08*a02);
  a13=(a13*a05);
  a27=(a13*a16);
  a27=(a26+a27);
  a28=(a25-a27);
  a28=(a06*a28);
  a27=(a27-a25);
  a27=(a06*a27);
  a28=(a28+a27);
  a28=(a28*a04);
  a19=(a19+a28);
  a28=(a15*a14);
  a27=(a06*a28);
  a25=(a08*a10);
  a29=(a06*a25);
  a30=(a27+a29);
  a25=(a25-a28);
  a25=(a22*a25);
  a31=(a00*a05);
  a31=(a31+a28);
  a25=(a25-a31);
  a28=(a30-a25);
  a20=(a20*a05);
  a28=(a28*a20);
  a19=(a19-a28);
  if (res[0]!=0) res[0][9]=a19;
  a19=arg[3]? arg[3][1] : 0;
  a28=(a07*a19);
  a32=9.8100000000000005e+00;
  a33=(a32*a05);
  a28=(a28-a33);
  a33=(a14*a02);
  a34=(a11*a10);
  a35=(a33-a34);
  a35=(a22*a35);
  a35=(a28+a35);
  a33=(a06*a33);
  a35=(a35+a33);
  a34=(a06*a34);
  a35=(a35+a34);
  a34=(a13*a10);
  a33=(a14*a24);
  a36=(a34-a33);
  a36=(a22*a36);
  a36=(a19+a36);
  a33=(a06*a33);
  a37=(a36-a33);
  a34=(a06*a34);
  a37=(a37-a34);
  a38=(a07*a37);
  a35=(a35+a38);
  if (res[0]!=0) res[0][10]=a35;
  if (res[0]!=0) res[0][11]=a01;
  a17=(a17+a18);
  a17=(a17+a12);
  a17=(a17*a04);
  a12=(a23-a26);
  a12=(a06*a12);
  a26=(a26-a23);
  a26=(a06*a26);
  a12=(a12+a26);
  a12=(a05*a12);
  a17=(a17-a12);
  a00=(a00*a04);
  a12=(a15*a13);
  a00=(a00-a12);
  a26=(a08*a24);
  a23=(a26-a12);
  a23=(a22*a23);
  a23=(a00+a23);
  a12=(a06*a12);
  a18=(a23-a12);
  a26=(a06*a26);
  a18=(a18-a26);
  a35=(a18*a20);
  a17=(a17-a35);
  if (res[0]!=0) res[0][12]=a17;
  a17=(a15*a09);
  a35=(a13*a02);
  a38=(a17-a35);
  a38=(a06*a38);
  a39=(a08*a16);
  a40=(a11*a24);
  a41=(a39-a40);
  a41=(a06*a41);
  a38=(a38+a41);
  a41=(a17-a39);
  a32=(a32*a04);
  a41=(a41+a32);
  a35=(a35-a39);
  a17=(a17-a40);
  a35=(a35+a17);
  a35=(a22*a35);
  a35=(a41+a35);
  a38=(a38-a35);
  a35=(a08*a15);
  a17=(a14*a10);
  a40=(a35+a17);
  a40=(a07*a40);
  a38=(a38-a40);
  if (res[0]!=0) res[0][13]=a38;
  if (res[0]!=0) res[0][14]=a01;
  a38=(a23*a04);
  a30=(a05*a30);
  a38=(a38-a30);
  if (res[0]!=0) res[0][15]=a38;
  a38=(a34+a33);
  if (res[0]!=0) res[0][16]=a38;
  if (res[0]!=0) res[0][17]=a01;
  a38=(a25-a27);
  a38=(a38-a29);
  a38=(a38*a04);
  a18=(a05*a18);
  a38=(a38-a18);
  if (res[0]!=0) res[0][18]=a38;
  a38=(a13*a24);
  a18=(a17-a38);
  if (res[0]!=0) res[0][19]=a18;
  if (res[0]!=0) res[0][20]=a01;
  a37=(a37*a04);
  a17=(a35-a17);
  a17=(a05*a17);
  a37=(a37-a17);
  if (res[0]!=0) res[0][21]=a37;
  a23=(a23+a12);
  a23=(a23+a26);
  if (res[0]!=0) res[0][22]=a23;
  if (res[0]!=0) res[0][23]=a01;
  a38=(a38-a35);
  a38=(a38*a04);
  a34=(a36+a34);
  a34=(a34+a33);
  a34=(a05*a34);
  a38=(a38-a34);
  if (res[0]!=0) res[0][24]=a38;
  a25=(a25+a27);
  a25=(a25+a29);
  if (res[0]!=0) res[0][25]=a25;
  if (res[0]!=0) res[0][26]=a01;
  a12=(a12+a26);
  a12=(a12*a04);
  a30=(a30-a12);
  if (res[0]!=0) res[0][27]=a30;
  if (res[0]!=0) res[0][28]=a36;
  if (res[0]!=0) res[0][29]=a01;
  if (res[0]!=0) res[0][30]=a01;
  if (res[0]!=0) res[0][31]=a15;
  if (res[0]!=0) res[0][32]=a01;
  if (res[0]!=0) res[0][33]=a01;
  a36=(a03*a15);
  a36=tanh(a36);
  if (res[0]!=0) res[0][34]=a36;
  if (res[0]!=0) res[0][35]=a01;
  a36=4.7999999999999998e-01;
  a30=(a36*a04);
  a12=arg[0]? arg[0][2] : 0;
  a26=sin(a12);
  a30=(a30*a26);
  a25=-4.7999999999999998e-01;
  a29=(a25*a05);
  a12=cos(a12);
  a29=(a29*a12);
  a30=(a30-a29);
  a30=(a30-a20);
  a20=arg[2]? arg[2][2] : 0;
  a29=(a15+a20);
  a27=(a14*a12);
  a38=(a13*a26);
  a27=(a27-a38);
  a38=(a29*a27);
  a34=(a06*a38);
  a33=(a12*a10);
  a35=(a24*a26);
  a33=(a33-a35);
  a35=arg[1]? arg[1][2] : 0;
  a23=(a08+a35);
  a37=(a33*a23);
  a17=(a06*a37);
  a18=(a34+a17);
  a37=(a37-a38);
  a37=(a22*a37);
  a38=(a12*a31);
  a40=(a00*a26);
  a38=(a38+a40);
  a40=(a20*a27);
  a38=(a38+a40);
  a37=(a37-a38);
  a38=(a18-a37);
  a38=(a30*a38);
  a40=(a36*a10);
  a40=(a40*a26);
  a39=(a25*a12);
  a32=(a39*a24);
  a40=(a40-a32);
  a40=(a40-a02);
  a02=(a40*a23);
  a32=(a36*a15);
  a32=(a32*a12);
  a16=(a16+a32);
  a32=(a12*a16);
  a15=(a25*a15);
  a15=(a15*a26);
  a42=(a15*a26);
  a32=(a32-a42);
  a42=(a36*a20);
  a32=(a32+a42);
  a43=(a13*a12);
  a44=(a14*a26);
  a43=(a43+a44);
  a44=(a32*a43);
  a45=(a02-a44);
  a24=(a12*a24);
  a10=(a10*a26);
  a24=(a24+a10);
  a10=(a36*a08);
  a10=(a10*a12);
  a09=(a09+a10);
  a10=(a12*a09);
  a08=(a25*a08);
  a08=(a08*a26);
  a46=(a26*a08);
  a10=(a10-a46);
  a35=(a36*a35);
  a10=(a10+a35);
  a35=(a24*a10);
  a14=(a36*a14);
  a14=(a14*a26);
  a13=(a25*a13);
  a13=(a13*a12);
  a14=(a14-a13);
  a14=(a14-a11);
  a11=(a29*a14);
  a13=(a35-a11);
  a45=(a45+a13);
  a45=(a06*a45);
  a35=(a11-a35);
  a44=(a44-a02);
  a35=(a35+a44);
  a35=(a06*a35);
  a45=(a45+a35);
  a35=(a12*a04);
  a44=(a05*a26);
  a35=(a35-a44);
  a45=(a45*a35);
  a38=(a38+a45);
  a45=(a32*a27);
  a08=(a12*a08);
  a09=(a26*a09);
  a08=(a08+a09);
  a09=(a24*a08);
  a44=(a45+a09);
  a44=(a06*a44);
  a13=(a33*a10);
  a15=(a12*a15);
  a16=(a16*a26);
  a15=(a15+a16);
  a16=(a15*a43);
  a46=(a13+a16);
  a46=(a06*a46);
  a44=(a44+a46);
  a46=(a36*a00);
  a46=(a46*a26);
  a39=(a39*a31);
  a46=(a46-a39);
  a21=(a21+a46);
  a46=(a42*a27);
  a21=(a21+a46);
  a46=(a45+a16);
  a39=(a09+a13);
  a46=(a46-a39);
  a46=(a22*a46);
  a21=(a21+a46);
  a44=(a44+a21);
  a05=(a05*a12);
  a04=(a04*a26);
  a05=(a05+a04);
  a44=(a44*a05);
  a38=(a38+a44);
  if (res[0]!=0) res[0][36]=a38;
  a38=(a36*a19);
  a38=(a38*a12);
  a28=(a28+a38);
  a38=(a12*a28);
  a44=(a25*a19);
  a44=(a44*a26);
  a41=(a41+a44);
  a44=(a41*a26);
  a38=(a38-a44);
  a44=arg[3]? arg[3][2] : 0;
  a04=(a36*a44);
  a38=(a38+a04);
  a04=(a20*a08);
  a38=(a38-a04);
  a04=(a15*a23);
  a46=(a40*a27);
  a39=(a04-a46);
  a47=(a33*a14);
  a48=(a29*a08);
  a49=(a47-a48);
  a39=(a39+a49);
  a39=(a22*a39);
  a38=(a38+a39);
  a48=(a48-a46);
  a48=(a06*a48);
  a38=(a38+a48);
  a04=(a04-a47);
  a04=(a06*a04);
  a38=(a38+a04);
  a25=(a25*a26);
  a04=(a25*a12);
  a47=(a36*a12);
  a07=(a07+a47);
  a47=(a07*a26);
  a04=(a04+a47);
  a47=(a24*a43);
  a48=(a29*a23);
  a46=(a47+a48);
  a46=(a04*a46);
  a46=(a38-a46);
  a07=(a07*a12);
  a25=(a25*a26);
  a07=(a07-a25);
  a19=(a19+a44);
  a44=(a33*a43);
  a25=(a24*a27);
  a39=(a44-a25);
  a39=(a22*a39);
  a19=(a19+a39);
  a25=(a06*a25);
  a39=(a19-a25);
  a44=(a06*a44);
  a39=(a39-a44);
  a49=(a07*a39);
  a46=(a46+a49);
  if (res[0]!=0) res[0][37]=a46;
  a46=(a36*a39);
  a38=(a38+a46);
  if (res[0]!=0) res[0][38]=a38;
  a00=(a12*a00);
  a31=(a31*a26);
  a00=(a00-a31);
  a31=(a20*a43);
  a00=(a00-a31);
  a31=(a24*a23);
  a38=(a29*a43);
  a46=(a31-a38);
  a46=(a22*a46);
  a00=(a00+a46);
  a38=(a06*a38);
  a46=(a00-a38);
  a31=(a06*a31);
  a46=(a46-a31);
  a30=(a30*a46);
  a16=(a16+a13);
  a16=(a06*a16);
  a21=(a21+a16);
  a09=(a09+a45);
  a09=(a06*a09);
  a21=(a21+a09);
  a21=(a21*a35);
  a30=(a30+a21);
  a15=(a15*a27);
  a02=(a02+a15);
  a08=(a33*a08);
  a08=(a08+a11);
  a11=(a02-a08);
  a11=(a06*a11);
  a08=(a08-a02);
  a08=(a06*a08);
  a11=(a11+a08);
  a11=(a11*a05);
  a30=(a30-a11);
  if (res[0]!=0) res[0][39]=a30;
  a40=(a40*a43);
  a29=(a29*a10);
  a43=(a40+a29);
  a43=(a06*a43);
  a24=(a24*a14);
  a32=(a32*a23);
  a14=(a24+a32);
  a06=(a06*a14);
  a43=(a43+a06);
  a12=(a12*a41);
  a28=(a28*a26);
  a12=(a12+a28);
  a10=(a20*a10);
  a42=(a42*a23);
  a10=(a10-a42);
  a12=(a12+a10);
  a29=(a29+a24);
  a40=(a40+a32);
  a29=(a29-a40);
  a22=(a22*a29);
  a12=(a12+a22);
  a43=(a43-a12);
  a12=(a25+a44);
  a12=(a12+a19);
  a04=(a04*a12);
  a04=(a43-a04);
  a33=(a33*a27);
  a27=(a33+a48);
  a07=(a07*a27);
  a04=(a04-a07);
  if (res[0]!=0) res[0][40]=a04;
  a36=(a36*a27);
  a43=(a43-a36);
  if (res[0]!=0) res[0][41]=a43;
  a43=(a00*a35);
  a18=(a18*a05);
  a43=(a43-a18);
  if (res[0]!=0) res[0][42]=a43;
  a43=(a44+a25);
  if (res[0]!=0) res[0][43]=a43;
  if (res[0]!=0) res[0][44]=a43;
  a43=(a37-a17);
  a43=(a43-a34);
  a43=(a43*a35);
  a46=(a46*a05);
  a43=(a43-a46);
  if (res[0]!=0) res[0][45]=a43;
  a43=(a33-a47);
  if (res[0]!=0) res[0][46]=a43;
  if (res[0]!=0) res[0][47]=a43;
  a39=(a39*a35);
  a33=(a48-a33);
  a33=(a33*a05);
  a39=(a39-a33);
  if (res[0]!=0) res[0][48]=a39;
  a00=(a00+a38);
  a00=(a00+a31);
  if (res[0]!=0) res[0][49]=a00;
  if (res[0]!=0) res[0][50]=a00;
  a47=(a47-a48);
  a47=(a47*a35);
  a44=(a19+a44);
  a44=(a44+a25);
  a44=(a44*a05);
  a47=(a47-a44);
  if (res[0]!=0) res[0][51]=a47;
  a37=(a37+a34);
  a37=(a37+a17);
  if (res[0]!=0) res[0][52]=a37;
  if (res[0]!=0) res[0][53]=a37;
  a17=(a17+a34);
  a17=(a17*a05);
  a38=(a38+a31);
  a38=(a38*a35);
  a17=(a17-a38);
  if (res[0]!=0) res[0][54]=a17;
  if (res[0]!=0) res[0][55]=a19;
  if (res[0]!=0) res[0][56]=a19;
  if (res[0]!=0) res[0][57]=a01;
  if (res[0]!=0) res[0][58]=a01;
  if (res[0]!=0) res[0][59]=a20;
  if (res[0]!=0) res[0][60]=a01;
  if (res[0]!=0) res[0][61]=a01;
  a03=(a03*a20);
  a03=tanh(a03);
  if (res[0]!=0) res[0][62]=a03;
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

/* H:(q[3],a_b[21])->(H[3x3]) */
static int casadi_f2(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14;
  a00=arg[1]? arg[1][0] : 0;
  a01=-2.;
  a02=arg[0]? arg[0][1] : 0;
  a03=sin(a02);
  a04=(a01*a03);
  a05=-4.5000000000000001e-01;
  a05=(a05*a03);
  a04=(a04*a05);
  a06=arg[1]? arg[1][3] : 0;
  a04=(a04*a06);
  a00=(a00+a04);
  a02=cos(a02);
  a04=(2.*a02);
  a04=(a04*a05);
  a07=arg[1]? arg[1][4] : 0;
  a04=(a04*a07);
  a00=(a00-a04);
  a04=casadi_sq(a02);
  a07=arg[1]? arg[1][5] : 0;
  a04=(a04*a07);
  a00=(a00+a04);
  a04=(-a03);
  a04=(2.*a04);
  a04=(a04*a02);
  a07=arg[1]? arg[1][6] : 0;
  a04=(a04*a07);
  a00=(a00+a04);
  a04=4.7999999999999998e-01;
  a07=(a04*a02);
  a08=arg[0]? arg[0][2] : 0;
  a09=sin(a08);
  a07=(a07*a09);
  a10=-4.7999999999999998e-01;
  a11=(a10*a03);
  a08=cos(a08);
  a11=(a11*a08);
  a07=(a07-a11);
  a07=(a07-a05);
  a05=(a01*a07);
  a11=(a03*a08);
  a12=(a02*a09);
  a11=(a11+a12);
  a05=(a05*a11);
  a12=arg[1]? arg[1][12] : 0;
  a05=(a05*a12);
  a00=(a00-a05);
  a07=(2.*a07);
  a05=(a08*a02);
  a13=(a03*a09);
  a05=(a05-a13);
  a07=(a07*a05);
  a13=arg[1]? arg[1][13] : 0;
  a07=(a07*a13);
  a00=(a00+a07);
  a07=casadi_sq(a05);
  a14=arg[1]? arg[1][14] : 0;
  a07=(a07*a14);
  a00=(a00+a07);
  a07=(2.*a05);
  a07=(a07*a11);
  a14=arg[1]? arg[1][15] : 0;
  a07=(a07*a14);
  a00=(a00-a07);
  if (res[0]!=0) res[0][0]=a00;
  a00=arg[1]? arg[1][7] : 0;
  a02=(a02*a00);
  a00=arg[1]? arg[1][8] : 0;
  a03=(a03*a00);
  a02=(a02-a03);
  a03=arg[1]? arg[1][16] : 0;
  a05=(a05*a03);
  a02=(a02+a05);
  a03=arg[1]? arg[1][17] : 0;
  a11=(a11*a03);
  a02=(a02-a11);
  if (res[0]!=0) res[0][1]=a02;
  a05=(a05-a11);
  if (res[0]!=0) res[0][2]=a05;
  if (res[0]!=0) res[0][3]=a02;
  a02=9.0000000000000002e-01;
  a02=(a02*a06);
  a06=arg[1]? arg[1][9] : 0;
  a02=(a02+a06);
  a06=4.5000000000000001e-01;
  a11=(a04*a08);
  a06=(a06+a11);
  a11=(a06*a08);
  a10=(a10*a09);
  a03=(a10*a09);
  a11=(a11-a03);
  a03=(2.*a11);
  a03=(a03*a12);
  a02=(a02+a03);
  a10=(a10*a08);
  a06=(a06*a09);
  a10=(a10+a06);
  a01=(a01*a10);
  a01=(a01*a13);
  a02=(a02+a01);
  a01=arg[1]? arg[1][18] : 0;
  a02=(a02+a01);
  if (res[0]!=0) res[0][4]=a02;
  a04=(a04+a11);
  a04=(a04*a12);
  a10=(a10*a13);
  a04=(a04-a10);
  a04=(a04+a01);
  if (res[0]!=0) res[0][5]=a04;
  if (res[0]!=0) res[0][6]=a05;
  if (res[0]!=0) res[0][7]=a04;
  a04=9.5999999999999996e-01;
  a04=(a04*a12);
  a04=(a04+a01);
  if (res[0]!=0) res[0][8]=a04;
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

/* C:(q[3],qd[3],a_b[21])->(C[3x3]) */
static int casadi_f3(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  casadi_real a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34, a35;
  casadi_real a36, a37, a38, a39, a40, a41, a42, a43, a44, a45, a46, a47;
  casadi_real a48, a49, a50, a51, a52, a53, a54, a55, a56, a57, a58, a59;
  casadi_real a60, a61, a62, a63, a64, a65, a66, a67;
  a00=arg[0]? arg[0][1] : 0;
  a01=cos(a00);
  a02=5.0000000000000000e-01;
  a00=sin(a00);
  a03=4.5000000000000001e-01;
  a04=arg[1]? arg[1][1] : 0;
  a05=(a03*a04);
  a06=(a00*a05);
  a07=-4.5000000000000001e-01;
  a08=(a07*a00);
  a09=(a04*a08);
  a10=(a06-a09);
  a10=(a02*a10);
  a09=(a09-a06);
  a09=(a02*a09);
  a10=(a10+a09);
  a10=(a01*a10);
  a09=-5.0000000000000000e-01;
  a06=(a05*a01);
  a11=(a09*a06);
  a12=(a02*a06);
  a11=(a11-a12);
  a11=(a00*a11);
  a10=(a10-a11);
  a11=(a04*a01);
  a12=(a11*a08);
  a10=(a10-a12);
  a12=arg[2]? arg[2][3] : 0;
  a10=(a10*a12);
  a06=(a01*a06);
  a13=(a04*a00);
  a14=(a09*a13);
  a15=(a02*a13);
  a16=(a14-a15);
  a17=(a16*a08);
  a06=(a06-a17);
  a17=arg[2]? arg[2][4] : 0;
  a06=(a06*a17);
  a10=(a10+a06);
  a06=(a01*a14);
  a18=(a02*a11);
  a19=(a00*a18);
  a06=(a06-a19);
  a20=arg[2]? arg[2][5] : 0;
  a06=(a06*a20);
  a10=(a10+a06);
  a06=(a09*a11);
  a21=(a06-a18);
  a21=(a01*a21);
  a16=(a00*a16);
  a21=(a21-a16);
  a16=arg[2]? arg[2][6] : 0;
  a21=(a21*a16);
  a10=(a10+a21);
  a21=arg[1]? arg[1][0] : 0;
  a22=(a21*a01);
  a23=(a22*a01);
  a24=(a00*a23);
  a25=(a21*a00);
  a26=(a25*a01);
  a27=(a00*a22);
  a28=(a26-a27);
  a28=(a09*a28);
  a27=(a02*a27);
  a29=(a28-a27);
  a26=(a02*a26);
  a29=(a29-a26);
  a30=(a01*a29);
  a24=(a24+a30);
  a30=arg[2]? arg[2][7] : 0;
  a24=(a24*a30);
  a10=(a10+a24);
  a24=(a00*a25);
  a31=(a01*a24);
  a32=(a28+a26);
  a32=(a32+a27);
  a32=(a00*a32);
  a31=(a31-a32);
  a32=arg[2]? arg[2][8] : 0;
  a31=(a31*a32);
  a10=(a10+a31);
  a31=(a01*a15);
  a19=(a19-a31);
  a31=arg[2]? arg[2][9] : 0;
  a19=(a19*a31);
  a10=(a10+a19);
  a19=4.7999999999999998e-01;
  a33=(a19*a01);
  a34=arg[0]? arg[0][2] : 0;
  a35=sin(a34);
  a33=(a33*a35);
  a36=-4.7999999999999998e-01;
  a37=(a36*a00);
  a34=cos(a34);
  a37=(a37*a34);
  a33=(a33-a37);
  a33=(a33-a08);
  a37=(a34*a01);
  a38=(a00*a35);
  a37=(a37-a38);
  a38=arg[1]? arg[1][2] : 0;
  a39=(a04+a38);
  a40=(a37*a39);
  a41=(a33*a40);
  a42=(a33*a39);
  a43=(a00*a34);
  a44=(a01*a35);
  a43=(a43+a44);
  a44=(a19*a04);
  a44=(a44*a34);
  a44=(a05+a44);
  a45=(a34*a44);
  a46=(a36*a04);
  a46=(a46*a35);
  a47=(a35*a46);
  a45=(a45-a47);
  a38=(a19*a38);
  a45=(a45+a38);
  a38=(a43*a45);
  a47=(a42+a38);
  a47=(a02*a47);
  a38=(a38+a42);
  a38=(a02*a38);
  a47=(a47-a38);
  a47=(a47*a37);
  a41=(a41+a47);
  a46=(a34*a46);
  a44=(a35*a44);
  a46=(a46+a44);
  a44=(a43*a46);
  a47=(a37*a45);
  a38=(a44+a47);
  a38=(a09*a38);
  a44=(a02*a44);
  a47=(a02*a47);
  a48=(a44+a47);
  a48=(a38-a48);
  a48=(a48*a43);
  a41=(a41-a48);
  a48=arg[2]? arg[2][12] : 0;
  a41=(a41*a48);
  a10=(a10+a41);
  a41=(a43*a39);
  a49=(a09*a41);
  a50=(a02*a41);
  a51=(a49-a50);
  a52=(a33*a51);
  a47=(a47-a38);
  a47=(a47+a44);
  a47=(a47*a37);
  a52=(a52+a47);
  a47=(a37*a46);
  a44=(a42-a47);
  a44=(a02*a44);
  a47=(a47-a42);
  a47=(a02*a47);
  a44=(a44+a47);
  a44=(a44*a43);
  a52=(a52-a44);
  a44=arg[2]? arg[2][13] : 0;
  a52=(a52*a44);
  a10=(a10+a52);
  a52=(a49*a37);
  a47=(a02*a40);
  a42=(a47*a43);
  a52=(a52-a42);
  a38=arg[2]? arg[2][14] : 0;
  a52=(a52*a38);
  a10=(a10+a52);
  a52=(a09*a40);
  a53=(a52-a47);
  a53=(a53*a37);
  a51=(a51*a43);
  a53=(a53-a51);
  a51=arg[2]? arg[2][15] : 0;
  a53=(a53*a51);
  a10=(a10+a53);
  a53=(a25*a34);
  a54=(a22*a35);
  a53=(a53+a54);
  a54=(a37*a53);
  a55=(a22*a34);
  a56=(a25*a35);
  a57=(a55-a56);
  a58=(a43*a57);
  a59=(a54-a58);
  a59=(a09*a59);
  a58=(a02*a58);
  a60=(a59-a58);
  a54=(a02*a54);
  a60=(a60-a54);
  a61=(a60*a37);
  a62=(a37*a57);
  a63=(a62*a43);
  a61=(a61+a63);
  a63=arg[2]? arg[2][16] : 0;
  a61=(a61*a63);
  a10=(a10+a61);
  a61=(a43*a53);
  a64=(a61*a37);
  a65=(a59+a54);
  a65=(a65+a58);
  a65=(a65*a43);
  a64=(a64-a65);
  a65=arg[2]? arg[2][17] : 0;
  a64=(a64*a65);
  a10=(a10+a64);
  a64=(a50*a37);
  a42=(a42-a64);
  a64=arg[2]? arg[2][18] : 0;
  a42=(a42*a64);
  a10=(a10+a42);
  if (res[0]!=0) res[0][0]=a10;
  a10=(a22*a08);
  a21=(a07*a21);
  a21=(a21*a00);
  a42=(a21*a01);
  a66=(a10-a42);
  a66=(a09*a66);
  a10=(a02*a10);
  a66=(a66+a10);
  a42=(a02*a42);
  a66=(a66+a42);
  a29=(a03*a29);
  a66=(a66+a29);
  a66=(a66*a12);
  a29=(a00*a21);
  a42=(a02*a29);
  a10=(a25*a08);
  a67=(a02*a10);
  a42=(a42+a67);
  a10=(a10-a29);
  a10=(a09*a10);
  a42=(a42+a10);
  a10=(a03*a23);
  a42=(a42+a10);
  a42=(a42*a17);
  a66=(a66-a42);
  a26=(a26+a27);
  a26=(a26*a20);
  a66=(a66+a26);
  a23=(a23-a24);
  a23=(a23*a16);
  a66=(a66+a23);
  a14=(a14+a15);
  a14=(a14*a30);
  a66=(a66+a14);
  a06=(a06+a18);
  a06=(a06*a32);
  a66=(a66+a06);
  a28=(a28*a31);
  a66=(a66+a28);
  a28=(a19*a22);
  a06=(a28*a35);
  a18=(a36*a25);
  a18=(a18*a34);
  a06=(a06-a18);
  a06=(a06-a21);
  a18=(a37*a06);
  a14=(a33*a57);
  a15=(a18-a14);
  a15=(a09*a15);
  a23=(a02*a14);
  a15=(a15-a23);
  a18=(a02*a18);
  a15=(a15-a18);
  a18=(a36*a35);
  a23=(a18*a34);
  a26=(a19*a34);
  a26=(a03+a26);
  a27=(a26*a35);
  a23=(a23+a27);
  a27=(a23*a61);
  a27=(a15-a27);
  a26=(a26*a34);
  a18=(a18*a35);
  a26=(a26-a18);
  a18=(a26*a60);
  a27=(a27+a18);
  a27=(a27*a48);
  a66=(a66+a27);
  a27=(a43*a06);
  a18=(a02*a27);
  a42=(a33*a53);
  a10=(a02*a42);
  a18=(a18+a10);
  a27=(a27-a42);
  a27=(a09*a27);
  a18=(a18-a27);
  a27=(a58+a54);
  a27=(a27+a59);
  a27=(a23*a27);
  a27=(a18-a27);
  a10=(a26*a62);
  a27=(a27-a10);
  a27=(a27*a44);
  a66=(a66+a27);
  a54=(a54+a58);
  a54=(a54*a38);
  a66=(a66+a54);
  a61=(a62-a61);
  a61=(a61*a51);
  a66=(a66+a61);
  a49=(a49+a50);
  a49=(a49*a63);
  a66=(a66+a49);
  a52=(a52+a47);
  a52=(a52*a65);
  a66=(a66+a52);
  a59=(a59*a64);
  a66=(a66+a59);
  if (res[0]!=0) res[0][1]=a66;
  a60=(a19*a60);
  a15=(a15+a60);
  a15=(a15*a48);
  a60=(a19*a62);
  a18=(a18-a60);
  a18=(a18*a44);
  a15=(a15+a18);
  a15=(a15+a54);
  a15=(a15+a61);
  a15=(a15+a49);
  a15=(a15+a52);
  a15=(a15+a59);
  if (res[0]!=0) res[0][2]=a15;
  a15=(a03*a25);
  a15=(a21-a15);
  a15=(a02*a15);
  a59=(a07*a25);
  a21=(a21+a59);
  a21=(a02*a21);
  a15=(a15-a21);
  a15=(a01*a15);
  a21=-2.2500000000000001e-01;
  a21=(a21*a22);
  a59=2.2500000000000001e-01;
  a59=(a59*a22);
  a21=(a21-a59);
  a21=(a00*a21);
  a15=(a15-a21);
  a21=(a08*a22);
  a15=(a15-a21);
  a15=(a15*a12);
  a03=(a03*a22);
  a12=(a01*a03);
  a08=(a08*a25);
  a12=(a12+a08);
  a12=(a12*a17);
  a15=(a15+a12);
  a12=(a02*a22);
  a08=(a00*a12);
  a21=(a02*a25);
  a59=(a01*a21);
  a08=(a08+a59);
  a08=(a08*a20);
  a15=(a15-a08);
  a01=(a01*a22);
  a24=(a24-a01);
  a24=(a24*a16);
  a15=(a15+a24);
  a13=(a13*a30);
  a15=(a15-a13);
  a11=(a11*a32);
  a15=(a15-a11);
  a22=(a09*a22);
  a00=(a00*a22);
  a00=(a00+a59);
  a00=(a00*a31);
  a15=(a15-a00);
  a00=(a26*a57);
  a31=(a02*a00);
  a59=(a23*a53);
  a11=(a02*a59);
  a13=(a31+a11);
  a28=(a28*a34);
  a24=(a19*a25);
  a24=(a24*a35);
  a28=(a28-a24);
  a03=(a03+a28);
  a00=(a00+a59);
  a00=(a09*a00);
  a03=(a03+a00);
  a13=(a13+a03);
  a13=(a13*a43);
  a56=(a56-a55);
  a33=(a33*a56);
  a13=(a13-a33);
  a13=(a13*a48);
  a15=(a15+a13);
  a03=(a03+a11);
  a03=(a03+a31);
  a03=(a37*a03);
  a03=(a03-a42);
  a31=(a23*a57);
  a11=(a31-a06);
  a11=(a02*a11);
  a31=(a06-a31);
  a31=(a02*a31);
  a11=(a11+a31);
  a11=(a11*a43);
  a03=(a03-a11);
  a03=(a03*a44);
  a15=(a15+a03);
  a03=(a02*a53);
  a11=(a37*a03);
  a31=(a02*a57);
  a13=(a43*a31);
  a13=(a11+a13);
  a13=(a13*a38);
  a15=(a15-a13);
  a56=(a56+a31);
  a38=(a09*a57);
  a33=(a56+a38);
  a33=(a37*a33);
  a55=(a53*a43);
  a33=(a33+a55);
  a33=(a33*a51);
  a15=(a15+a33);
  a41=(a41*a63);
  a15=(a15-a41);
  a40=(a40*a65);
  a15=(a15-a40);
  a33=(a43*a38);
  a11=(a11+a33);
  a11=(a11*a64);
  a15=(a15-a11);
  if (res[0]!=0) res[0][3]=a15;
  a07=(a07*a04);
  a04=(a05+a07);
  a15=(a02*a04);
  a05=(a05-a15);
  a05=(a05+a07);
  a05=(a05*a17);
  a25=(a09*a25);
  a21=(a21+a25);
  a21=(a21*a30);
  a05=(a05-a21);
  a22=(a22+a12);
  a22=(a22*a32);
  a05=(a05+a22);
  a23=(a23*a39);
  a22=(a23-a46);
  a22=(a09*a22);
  a35=(a35*a04);
  a22=(a22-a35);
  a35=(a02*a23);
  a22=(a22+a35);
  a35=(a02*a46);
  a22=(a22+a35);
  a32=(a22-a23);
  a32=(a32*a48);
  a05=(a05+a32);
  a26=(a26*a39);
  a32=(a02*a26);
  a12=(a02*a45);
  a32=(a32+a12);
  a34=(a34*a04);
  a04=(a45-a26);
  a04=(a09*a04);
  a34=(a34+a04);
  a32=(a32-a34);
  a34=(a32-a26);
  a34=(a34*a44);
  a05=(a05+a34);
  a34=(a09*a53);
  a03=(a03+a34);
  a03=(a03*a63);
  a05=(a05-a03);
  a56=(a56+a31);
  a56=(a56*a65);
  a05=(a05+a56);
  if (res[0]!=0) res[0][4]=a05;
  a22=(a22*a48);
  a05=(a36*a39);
  a32=(a32+a05);
  a32=(a32*a44);
  a22=(a22+a32);
  a22=(a22-a03);
  a22=(a22+a56);
  if (res[0]!=0) res[0][5]=a22;
  a36=(a36*a53);
  a36=(a06-a36);
  a36=(a02*a36);
  a53=(a19*a53);
  a53=(a53+a06);
  a53=(a02*a53);
  a36=(a36-a53);
  a36=(a37*a36);
  a14=(a14+a36);
  a36=-2.3999999999999999e-01;
  a36=(a36*a57);
  a53=2.3999999999999999e-01;
  a06=(a53*a57);
  a36=(a36-a06);
  a43=(a43*a36);
  a14=(a14-a43);
  a14=(a14*a48);
  a19=(a19*a57);
  a37=(a37*a19);
  a37=(a37-a42);
  a37=(a37*a44);
  a14=(a14+a37);
  a14=(a14-a13);
  a55=(a55-a62);
  a55=(a55*a51);
  a14=(a14+a55);
  a14=(a14-a41);
  a14=(a14-a40);
  a14=(a14-a11);
  if (res[0]!=0) res[0][6]=a14;
  a09=(a09*a46);
  a09=(a09+a35);
  a23=(a09-a23);
  a23=(a23*a48);
  a53=(a53*a39);
  a53=(a53+a12);
  a45=(a05+a45);
  a02=(a02*a45);
  a53=(a53-a02);
  a26=(a53-a26);
  a26=(a26*a44);
  a23=(a23+a26);
  a23=(a23-a03);
  a38=(a38+a31);
  a38=(a38*a65);
  a23=(a23+a38);
  if (res[0]!=0) res[0][7]=a23;
  a09=(a09*a48);
  a53=(a53+a05);
  a53=(a53*a44);
  a09=(a09+a53);
  a09=(a09-a03);
  a09=(a09+a38);
  if (res[0]!=0) res[0][8]=a09;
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

/* G:(q[3],a_b[21])->(G[3]) */
static int casadi_f4(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a0, a1, a2, a3, a4, a5, a6;
  a0=0.;
  if (res[0]!=0) res[0][0]=a0;
  a0=9.8100000000000005e+00;
  a1=arg[0]? arg[0][1] : 0;
  a2=sin(a1);
  a2=(a0*a2);
  a3=arg[1]? arg[1][3] : 0;
  a3=(a2*a3);
  a1=cos(a1);
  a0=(a0*a1);
  a1=arg[1]? arg[1][4] : 0;
  a1=(a0*a1);
  a3=(a3+a1);
  a1=arg[0]? arg[0][2] : 0;
  a4=cos(a1);
  a5=(a4*a2);
  a1=sin(a1);
  a6=(a0*a1);
  a5=(a5+a6);
  a6=arg[1]? arg[1][12] : 0;
  a5=(a5*a6);
  a3=(a3+a5);
  a4=(a4*a0);
  a2=(a2*a1);
  a4=(a4-a2);
  a2=arg[1]? arg[1][13] : 0;
  a4=(a4*a2);
  a3=(a3+a4);
  a3=(-a3);
  if (res[0]!=0) res[0][1]=a3;
  a5=(a5+a4);
  a5=(-a5);
  if (res[0]!=0) res[0][2]=a5;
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

/* inverse_dynamics:(q[3],qd[3],qdd[3],a_b[21])->(tau[3]) */
static int casadi_f5(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  casadi_real a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34, a35;
  casadi_real a36, a37, a38, a39, a40, a41, a42, a43, a44, a45, a46, a47;
  casadi_real a48, a49, a50, a51, a52, a53, a54, a55, a56, a57;
  a00=arg[2]? arg[2][0] : 0;
  a01=arg[3]? arg[3][0] : 0;
  a01=(a00*a01);
  a02=arg[1]? arg[1][0] : 0;
  a03=arg[3]? arg[3][1] : 0;
  a03=(a02*a03);
  a01=(a01+a03);
  a03=100.;
  a04=(a03*a02);
  a04=tanh(a04);
  a05=arg[3]? arg[3][2] : 0;
  a04=(a04*a05);
  a01=(a01+a04);
  a04=arg[0]? arg[0][1] : 0;
  a05=sin(a04);
  a04=cos(a04);
  a06=(a02*a04);
  a07=4.5000000000000001e-01;
  a08=arg[1]? arg[1][1] : 0;
  a09=(a07*a08);
  a10=(a06*a09);
  a11=-4.5000000000000001e-01;
  a12=(a11*a00);
  a12=(a12*a05);
  a12=(a10-a12);
  a10=(a10+a12);
  a13=(a05*a10);
  a14=(a11*a05);
  a15=(a08*a06);
  a16=(a00*a05);
  a17=(a16+a15);
  a18=(a15+a17);
  a19=(a14*a18);
  a13=(a13-a19);
  a19=arg[3]? arg[3][3] : 0;
  a13=(a13*a19);
  a01=(a01+a13);
  a10=(a04*a10);
  a00=(a00*a04);
  a13=(a02*a05);
  a20=(a08*a13);
  a21=(a00-a20);
  a22=(a21-a20);
  a23=(a14*a22);
  a10=(a10-a23);
  a23=arg[3]? arg[3][4] : 0;
  a10=(a10*a23);
  a01=(a01+a10);
  a10=(a21*a04);
  a15=(a05*a15);
  a10=(a10-a15);
  a24=arg[3]? arg[3][5] : 0;
  a10=(a10*a24);
  a01=(a01+a10);
  a22=(a05*a22);
  a18=(a04*a18);
  a22=(a22+a18);
  a18=arg[3]? arg[3][6] : 0;
  a22=(a22*a18);
  a01=(a01-a22);
  a22=arg[2]? arg[2][1] : 0;
  a10=(a06*a13);
  a25=(a22-a10);
  a26=(a04*a25);
  a27=casadi_sq(a08);
  a28=casadi_sq(a06);
  a29=(a27-a28);
  a29=(a05*a29);
  a26=(a26-a29);
  a29=arg[3]? arg[3][7] : 0;
  a26=(a26*a29);
  a01=(a01+a26);
  a26=casadi_sq(a13);
  a30=(a26-a27);
  a30=(a04*a30);
  a31=(a22+a10);
  a31=(a05*a31);
  a30=(a30-a31);
  a31=arg[3]? arg[3][8] : 0;
  a30=(a30*a31);
  a01=(a01+a30);
  a20=(a20*a04);
  a15=(a15-a20);
  a20=arg[3]? arg[3][9] : 0;
  a15=(a15*a20);
  a01=(a01+a15);
  a15=4.7999999999999998e-01;
  a30=(a15*a04);
  a32=arg[0]? arg[0][2] : 0;
  a33=sin(a32);
  a30=(a30*a33);
  a34=-4.7999999999999998e-01;
  a35=(a34*a05);
  a32=cos(a32);
  a35=(a35*a32);
  a30=(a30-a35);
  a30=(a30-a14);
  a14=(a06*a32);
  a35=(a13*a33);
  a14=(a14-a35);
  a35=arg[1]? arg[1][2] : 0;
  a36=(a08+a35);
  a37=(a14*a36);
  a38=(a35*a14);
  a39=(a32*a17);
  a40=(a21*a33);
  a39=(a39+a40);
  a38=(a38+a39);
  a39=(a37+a38);
  a39=(a30*a39);
  a40=(a15*a06);
  a40=(a40*a33);
  a41=(a34*a13);
  a41=(a41*a32);
  a40=(a40-a41);
  a11=(a11*a02);
  a11=(a11*a05);
  a40=(a40-a11);
  a02=(a40*a36);
  a41=(a13*a32);
  a42=(a06*a33);
  a41=(a41+a42);
  a42=(a15*a08);
  a42=(a42*a32);
  a42=(a09+a42);
  a43=(a32*a42);
  a44=(a34*a08);
  a44=(a44*a33);
  a45=(a33*a44);
  a43=(a43-a45);
  a45=(a15*a35);
  a43=(a43+a45);
  a46=(a41*a43);
  a47=(a02-a46);
  a46=(a46-a02);
  a47=(a47+a46);
  a46=(a32*a04);
  a02=(a05*a33);
  a46=(a46-a02);
  a47=(a47*a46);
  a39=(a39+a47);
  a47=(a14*a43);
  a44=(a32*a44);
  a42=(a33*a42);
  a44=(a44+a42);
  a42=(a41*a44);
  a02=(a47+a42);
  a48=(a15*a21);
  a48=(a48*a33);
  a49=(a34*a32);
  a49=(a49*a17);
  a48=(a48-a49);
  a12=(a12+a48);
  a48=(a14*a45);
  a12=(a12+a48);
  a02=(a02+a12);
  a48=(a05*a32);
  a49=(a04*a33);
  a48=(a48+a49);
  a02=(a02*a48);
  a39=(a39+a02);
  a02=arg[3]? arg[3][12] : 0;
  a39=(a39*a02);
  a01=(a01+a39);
  a21=(a32*a21);
  a17=(a17*a33);
  a21=(a21-a17);
  a17=(a35*a41);
  a21=(a21-a17);
  a17=(a41*a36);
  a39=(a21-a17);
  a30=(a30*a39);
  a42=(a42+a47);
  a12=(a12+a42);
  a12=(a12*a46);
  a30=(a30+a12);
  a12=arg[3]? arg[3][13] : 0;
  a30=(a30*a12);
  a01=(a01+a30);
  a30=(a21*a46);
  a42=(a37*a48);
  a30=(a30-a42);
  a47=arg[3]? arg[3][14] : 0;
  a30=(a30*a47);
  a01=(a01+a30);
  a39=(a39*a48);
  a30=(a38+a37);
  a30=(a30*a46);
  a39=(a39+a30);
  a30=arg[3]? arg[3][15] : 0;
  a39=(a39*a30);
  a01=(a01-a39);
  a39=arg[2]? arg[2][2] : 0;
  a49=(a22+a39);
  a50=(a14*a41);
  a51=(a49-a50);
  a52=(a51*a46);
  a53=casadi_sq(a36);
  a54=casadi_sq(a14);
  a55=(a53-a54);
  a55=(a55*a48);
  a52=(a52-a55);
  a55=arg[3]? arg[3][16] : 0;
  a52=(a52*a55);
  a01=(a01+a52);
  a52=casadi_sq(a41);
  a56=(a52-a53);
  a56=(a56*a46);
  a57=(a49+a50);
  a57=(a57*a48);
  a56=(a56-a57);
  a57=arg[3]? arg[3][17] : 0;
  a56=(a56*a57);
  a01=(a01+a56);
  a46=(a17*a46);
  a42=(a42-a46);
  a46=arg[3]? arg[3][18] : 0;
  a42=(a42*a46);
  a01=(a01+a42);
  if (res[0]!=0) res[0][0]=a01;
  a01=(a07*a22);
  a42=9.8100000000000005e+00;
  a05=(a42*a05);
  a01=(a01-a05);
  a06=(a06*a11);
  a06=(a01+a06);
  a25=(a07*a25);
  a06=(a06+a25);
  a06=(a06*a19);
  a09=(a08*a09);
  a13=(a13*a11);
  a09=(a09-a13);
  a42=(a42*a04);
  a09=(a09-a42);
  a27=(a27+a28);
  a27=(a07*a27);
  a09=(a09-a27);
  a09=(a09*a23);
  a06=(a06+a09);
  a10=(a10*a24);
  a06=(a06+a10);
  a28=(a28-a26);
  a28=(a28*a18);
  a06=(a06+a28);
  a00=(a00*a29);
  a06=(a06+a00);
  a16=(a16*a31);
  a06=(a06-a16);
  a20=(a22*a20);
  a06=(a06+a20);
  a20=arg[3]? arg[3][10] : 0;
  a20=(a08*a20);
  a06=(a06+a20);
  a08=(a03*a08);
  a08=tanh(a08);
  a20=arg[3]? arg[3][11] : 0;
  a08=(a08*a20);
  a06=(a06+a08);
  a08=(a15*a22);
  a08=(a08*a32);
  a01=(a01+a08);
  a08=(a32*a01);
  a22=(a34*a22);
  a22=(a22*a33);
  a42=(a42+a22);
  a22=(a33*a42);
  a08=(a08-a22);
  a39=(a15*a39);
  a08=(a08+a39);
  a39=(a35*a44);
  a08=(a08-a39);
  a44=(a44*a36);
  a14=(a14*a40);
  a44=(a44-a14);
  a08=(a08+a44);
  a44=(a52+a53);
  a34=(a34*a33);
  a14=(a34*a32);
  a39=(a15*a32);
  a07=(a07+a39);
  a39=(a07*a33);
  a14=(a14+a39);
  a44=(a44*a14);
  a44=(a08-a44);
  a07=(a07*a32);
  a34=(a34*a33);
  a07=(a07-a34);
  a34=(a07*a51);
  a44=(a44+a34);
  a44=(a44*a02);
  a06=(a06+a44);
  a41=(a41*a40);
  a40=(a36*a43);
  a41=(a41+a40);
  a32=(a32*a42);
  a33=(a33*a01);
  a32=(a32+a33);
  a43=(a35*a43);
  a36=(a36*a45);
  a43=(a43-a36);
  a32=(a32+a43);
  a41=(a41-a32);
  a32=(a50+a49);
  a14=(a14*a32);
  a14=(a41-a14);
  a53=(a54+a53);
  a07=(a53*a07);
  a14=(a14-a07);
  a14=(a14*a12);
  a06=(a06+a14);
  a50=(a50*a47);
  a06=(a06+a50);
  a54=(a54-a52);
  a54=(a54*a30);
  a06=(a06+a54);
  a21=(a21+a17);
  a21=(a21*a55);
  a06=(a06+a21);
  a37=(a37-a38);
  a37=(a37*a57);
  a06=(a06+a37);
  a49=(a49*a46);
  a06=(a06+a49);
  if (res[0]!=0) res[0][1]=a06;
  a51=(a15*a51);
  a08=(a08+a51);
  a08=(a08*a02);
  a15=(a15*a53);
  a41=(a41-a15);
  a41=(a41*a12);
  a08=(a08+a41);
  a08=(a08+a50);
  a08=(a08+a54);
  a08=(a08+a21);
  a08=(a08+a37);
  a08=(a08+a49);
  a49=arg[3]? arg[3][19] : 0;
  a49=(a35*a49);
  a08=(a08+a49);
  a03=(a03*a35);
  a03=tanh(a03);
  a35=arg[3]? arg[3][20] : 0;
  a03=(a03*a35);
  a08=(a08+a03);
  if (res[0]!=0) res[0][2]=a08;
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

/* adaptive_step:(q[3],qd[3],q_des[3],qd_des[3],qdd_des[3],a_hat[21],lam[3],kd[3],gamma_inv[21],dt,adapt,a_min[21],tau_max[3])->(tau_a[3],tau_d[3],s[3],a_next[21],eps[3],tau_cmd[3]) */
static int casadi_f6(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a000, a001, a002, a003, a004, a005, a006, a007, a008, a009, a010, a011;
  casadi_real a012, a013, a014, a015, a016, a017, a018, a019, a020, a021, a022, a023;
  casadi_real a024, a025, a026, a027, a028, a029, a030, a031, a032, a033, a034, a035;
  casadi_real a036, a037, a038, a039, a040, a041, a042, a043, a044, a045, a046, a047;
  casadi_real a048, a049, a050, a051, a052, a053, a054, a055, a056, a057, a058, a059;
  casadi_real a060, a061, a062, a063, a064, a065, a066, a067, a068, a069, a070, a071;
  casadi_real a072, a073, a074, a075, a076, a077, a078, a079, a080, a081, a082, a083;
  casadi_real a084, a085, a086, a087, a088, a089, a090, a091, a092, a093, a094, a095;
  casadi_real a096, a097, a098, a099, a100, a101, a102, a103, a104, a105, a106, a107;
  casadi_real a108, a109, a110, a111, a112, a113, a114, a115, a116, a117, a118, a119;
  casadi_real a120, a121, a122, a123, a124, a125, a126, a127, a128, a129, a130, a131;
  casadi_real a132, a133, a134, a135, a136, a137, a138, a139;
  a000=arg[4]? arg[4][0] : 0;
  a001=arg[6]? arg[6][0] : 0;
  a002=arg[1]? arg[1][0] : 0;
  a003=arg[3]? arg[3][0] : 0;
  a004=(a002-a003);
  a004=(a001*a004);
  a004=(a000-a004);
  a005=arg[5]? arg[5][0] : 0;
  a006=(a004*a005);
  a007=arg[0]? arg[0][0] : 0;
  a008=arg[2]? arg[2][0] : 0;
  a009=(a007-a008);
  a009=(a001*a009);
  a009=(a003-a009);
  a010=arg[5]? arg[5][1] : 0;
  a011=(a009*a010);
  a006=(a006+a011);
  a011=100.;
  a012=(a011*a009);
  a012=tanh(a012);
  a013=arg[5]? arg[5][2] : 0;
  a014=(a012*a013);
  a006=(a006+a014);
  a014=arg[0]? arg[0][1] : 0;
  a015=sin(a014);
  a016=5.0000000000000000e-01;
  a017=4.5000000000000001e-01;
  a018=arg[1]? arg[1][1] : 0;
  a019=(a017*a018);
  a020=cos(a014);
  a021=(a009*a020);
  a022=(a019*a021);
  a023=(a016*a022);
  a024=(a002*a020);
  a025=arg[3]? arg[3][1] : 0;
  a026=arg[6]? arg[6][1] : 0;
  a027=arg[2]? arg[2][1] : 0;
  a028=(a014-a027);
  a028=(a026*a028);
  a028=(a025-a028);
  a029=(a017*a028);
  a030=(a024*a029);
  a031=(a016*a030);
  a032=(a023+a031);
  a033=-4.5000000000000001e-01;
  a034=(a033*a004);
  a034=(a034*a015);
  a034=(a030-a034);
  a035=-5.0000000000000000e-01;
  a030=(a030-a022);
  a030=(a035*a030);
  a030=(a034+a030);
  a032=(a032+a030);
  a032=(a015*a032);
  a022=(a033*a002);
  a022=(a022*a015);
  a036=(a028*a022);
  a037=(a009*a015);
  a038=(a019*a037);
  a038=(a036+a038);
  a039=(a033*a009);
  a039=(a039*a015);
  a040=(a018*a039);
  a041=(a002*a015);
  a042=(a041*a029);
  a042=(a040+a042);
  a043=(a038-a042);
  a043=(a016*a043);
  a042=(a042-a038);
  a042=(a016*a042);
  a043=(a043+a042);
  a043=(a043*a020);
  a032=(a032+a043);
  a043=(a028*a024);
  a042=(a016*a043);
  a038=(a018*a021);
  a044=(a016*a038);
  a045=(a042+a044);
  a038=(a038-a043);
  a038=(a035*a038);
  a046=(a004*a015);
  a046=(a046+a043);
  a038=(a038-a046);
  a043=(a045-a038);
  a047=(a033*a015);
  a043=(a043*a047);
  a032=(a032-a043);
  a043=arg[5]? arg[5][3] : 0;
  a048=(a032*a043);
  a006=(a006+a048);
  a030=(a030+a031);
  a030=(a030+a023);
  a030=(a030*a020);
  a023=(a036-a040);
  a023=(a016*a023);
  a040=(a040-a036);
  a040=(a016*a040);
  a023=(a023+a040);
  a023=(a015*a023);
  a030=(a030-a023);
  a023=(a004*a020);
  a040=(a028*a041);
  a023=(a023-a040);
  a036=(a018*a037);
  a031=(a036-a040);
  a031=(a035*a031);
  a031=(a023+a031);
  a040=(a016*a040);
  a048=(a031-a040);
  a036=(a016*a036);
  a048=(a048-a036);
  a049=(a048*a047);
  a030=(a030-a049);
  a049=arg[5]? arg[5][4] : 0;
  a050=(a030*a049);
  a006=(a006+a050);
  a050=(a031*a020);
  a045=(a015*a045);
  a050=(a050-a045);
  a051=arg[5]? arg[5][5] : 0;
  a052=(a050*a051);
  a006=(a006+a052);
  a052=(a038-a042);
  a052=(a052-a044);
  a052=(a052*a020);
  a048=(a015*a048);
  a052=(a052-a048);
  a048=arg[5]? arg[5][6] : 0;
  a053=(a052*a048);
  a006=(a006+a053);
  a053=arg[4]? arg[4][1] : 0;
  a054=(a018-a025);
  a054=(a026*a054);
  a054=(a053-a054);
  a055=(a041*a021);
  a056=(a024*a037);
  a057=(a055-a056);
  a057=(a035*a057);
  a057=(a054+a057);
  a056=(a016*a056);
  a058=(a057-a056);
  a055=(a016*a055);
  a058=(a058-a055);
  a059=(a058*a020);
  a060=(a018*a028);
  a061=(a024*a021);
  a062=(a060-a061);
  a062=(a015*a062);
  a059=(a059-a062);
  a062=arg[5]? arg[5][7] : 0;
  a063=(a059*a062);
  a006=(a006+a063);
  a063=(a041*a037);
  a064=(a063-a060);
  a064=(a064*a020);
  a065=(a057+a055);
  a065=(a065+a056);
  a065=(a015*a065);
  a064=(a064-a065);
  a065=arg[5]? arg[5][8] : 0;
  a066=(a064*a065);
  a006=(a006+a066);
  a066=(a040+a036);
  a066=(a066*a020);
  a045=(a045-a066);
  a066=arg[5]? arg[5][9] : 0;
  a067=(a045*a066);
  a006=(a006+a067);
  a067=4.7999999999999998e-01;
  a068=(a067*a020);
  a069=arg[0]? arg[0][2] : 0;
  a070=sin(a069);
  a068=(a068*a070);
  a071=-4.7999999999999998e-01;
  a072=(a071*a015);
  a073=cos(a069);
  a072=(a072*a073);
  a068=(a068-a072);
  a068=(a068-a047);
  a047=arg[3]? arg[3][2] : 0;
  a072=arg[6]? arg[6][2] : 0;
  a074=arg[2]? arg[2][2] : 0;
  a075=(a069-a074);
  a075=(a072*a075);
  a075=(a047-a075);
  a076=(a028+a075);
  a077=(a024*a073);
  a078=(a041*a070);
  a077=(a077-a078);
  a078=(a076*a077);
  a079=(a016*a078);
  a080=(a073*a021);
  a081=(a037*a070);
  a080=(a080-a081);
  a081=arg[1]? arg[1][2] : 0;
  a082=(a018+a081);
  a083=(a080*a082);
  a084=(a016*a083);
  a085=(a079+a084);
  a083=(a083-a078);
  a083=(a035*a083);
  a078=(a073*a046);
  a086=(a023*a070);
  a078=(a078+a086);
  a086=(a075*a077);
  a078=(a078+a086);
  a083=(a083-a078);
  a078=(a085-a083);
  a078=(a068*a078);
  a086=(a067*a021);
  a086=(a086*a070);
  a087=(a071*a073);
  a088=(a087*a037);
  a086=(a086-a088);
  a086=(a086-a039);
  a088=(a086*a082);
  a089=(a067*a028);
  a089=(a089*a073);
  a089=(a029+a089);
  a090=(a073*a089);
  a091=(a071*a028);
  a091=(a091*a070);
  a092=(a091*a070);
  a090=(a090-a092);
  a092=(a067*a075);
  a090=(a090+a092);
  a093=(a041*a073);
  a094=(a024*a070);
  a093=(a093+a094);
  a094=(a090*a093);
  a095=(a088-a094);
  a096=(a073*a037);
  a097=(a021*a070);
  a096=(a096+a097);
  a097=(a067*a018);
  a097=(a097*a073);
  a097=(a019+a097);
  a098=(a073*a097);
  a099=(a071*a018);
  a099=(a099*a070);
  a100=(a070*a099);
  a098=(a098-a100);
  a100=(a067*a081);
  a098=(a098+a100);
  a100=(a096*a098);
  a101=(a067*a024);
  a101=(a101*a070);
  a102=(a071*a041);
  a102=(a102*a073);
  a101=(a101-a102);
  a101=(a101-a022);
  a102=(a076*a101);
  a103=(a100-a102);
  a095=(a095+a103);
  a095=(a016*a095);
  a100=(a102-a100);
  a094=(a094-a088);
  a100=(a100+a094);
  a100=(a016*a100);
  a095=(a095+a100);
  a100=(a073*a020);
  a094=(a015*a070);
  a100=(a100-a094);
  a095=(a095*a100);
  a078=(a078+a095);
  a095=(a090*a077);
  a099=(a073*a099);
  a097=(a070*a097);
  a099=(a099+a097);
  a097=(a096*a099);
  a094=(a095+a097);
  a094=(a016*a094);
  a103=(a080*a098);
  a091=(a073*a091);
  a089=(a089*a070);
  a091=(a091+a089);
  a089=(a091*a093);
  a104=(a103+a089);
  a104=(a016*a104);
  a094=(a094+a104);
  a104=(a067*a023);
  a104=(a104*a070);
  a087=(a087*a046);
  a104=(a104-a087);
  a034=(a034+a104);
  a104=(a092*a077);
  a034=(a034+a104);
  a104=(a095+a089);
  a087=(a097+a103);
  a104=(a104-a087);
  a104=(a035*a104);
  a034=(a034+a104);
  a094=(a094+a034);
  a104=(a015*a073);
  a087=(a020*a070);
  a104=(a104+a087);
  a094=(a094*a104);
  a078=(a078+a094);
  a094=arg[5]? arg[5][12] : 0;
  a087=(a078*a094);
  a006=(a006+a087);
  a023=(a073*a023);
  a046=(a046*a070);
  a023=(a023-a046);
  a046=(a075*a093);
  a023=(a023-a046);
  a046=(a096*a082);
  a087=(a076*a093);
  a105=(a046-a087);
  a105=(a035*a105);
  a023=(a023+a105);
  a087=(a016*a087);
  a105=(a023-a087);
  a046=(a016*a046);
  a105=(a105-a046);
  a068=(a068*a105);
  a089=(a089+a103);
  a089=(a016*a089);
  a034=(a034+a089);
  a097=(a097+a095);
  a097=(a016*a097);
  a034=(a034+a097);
  a034=(a034*a100);
  a068=(a068+a034);
  a034=(a091*a077);
  a088=(a088+a034);
  a034=(a080*a099);
  a034=(a034+a102);
  a102=(a088-a034);
  a102=(a016*a102);
  a034=(a034-a088);
  a034=(a016*a034);
  a102=(a102+a034);
  a102=(a102*a104);
  a068=(a068-a102);
  a102=arg[5]? arg[5][13] : 0;
  a034=(a068*a102);
  a006=(a006+a034);
  a034=(a023*a100);
  a085=(a085*a104);
  a034=(a034-a085);
  a085=arg[5]? arg[5][14] : 0;
  a088=(a034*a085);
  a006=(a006+a088);
  a088=(a083-a084);
  a088=(a088-a079);
  a088=(a088*a100);
  a105=(a105*a104);
  a088=(a088-a105);
  a105=arg[5]? arg[5][15] : 0;
  a097=(a088*a105);
  a006=(a006+a097);
  a097=arg[4]? arg[4][2] : 0;
  a095=(a081-a047);
  a095=(a072*a095);
  a095=(a097-a095);
  a089=(a054+a095);
  a103=(a080*a093);
  a106=(a096*a077);
  a107=(a103-a106);
  a107=(a035*a107);
  a089=(a089+a107);
  a106=(a016*a106);
  a107=(a089-a106);
  a103=(a016*a103);
  a107=(a107-a103);
  a108=(a107*a100);
  a109=(a076*a082);
  a110=(a080*a077);
  a111=(a109-a110);
  a111=(a111*a104);
  a108=(a108-a111);
  a111=arg[5]? arg[5][16] : 0;
  a112=(a108*a111);
  a006=(a006+a112);
  a112=(a096*a093);
  a113=(a112-a109);
  a113=(a113*a100);
  a114=(a089+a103);
  a114=(a114+a106);
  a114=(a114*a104);
  a113=(a113-a114);
  a114=arg[5]? arg[5][17] : 0;
  a115=(a113*a114);
  a006=(a006+a115);
  a115=(a084+a079);
  a115=(a115*a104);
  a104=(a087+a046);
  a104=(a104*a100);
  a115=(a115-a104);
  a104=arg[5]? arg[5][18] : 0;
  a100=(a115*a104);
  a006=(a006+a100);
  a100=arg[7]? arg[7][0] : 0;
  a116=(a002-a009);
  a117=(a100*a116);
  a006=(a006-a117);
  a007=(a007+a014);
  a007=(a007+a069);
  a007=(a007+a002);
  a007=(a007+a018);
  a007=(a007+a081);
  a007=(a007+a008);
  a007=(a007+a027);
  a007=(a007+a074);
  a007=(a007+a003);
  a007=(a007+a025);
  a007=(a007+a047);
  a007=(a007+a000);
  a007=(a007+a053);
  a007=(a007+a097);
  a007=(a007+a005);
  a007=(a007+a010);
  a007=(a007+a013);
  a007=(a007+a043);
  a007=(a007+a049);
  a007=(a007+a051);
  a007=(a007+a048);
  a007=(a007+a062);
  a007=(a007+a065);
  a007=(a007+a066);
  a008=arg[5]? arg[5][10] : 0;
  a007=(a007+a008);
  a002=arg[5]? arg[5][11] : 0;
  a007=(a007+a002);
  a007=(a007+a094);
  a007=(a007+a102);
  a007=(a007+a085);
  a007=(a007+a105);
  a007=(a007+a111);
  a007=(a007+a114);
  a007=(a007+a104);
  a069=arg[5]? arg[5][19] : 0;
  a007=(a007+a069);
  a014=arg[5]? arg[5][20] : 0;
  a007=(a007+a014);
  a007=(a007+a001);
  a007=(a007+a026);
  a007=(a007+a072);
  a007=(a007+a100);
  a100=arg[7]? arg[7][1] : 0;
  a007=(a007+a100);
  a072=arg[7]? arg[7][2] : 0;
  a007=(a007+a072);
  a026=arg[8]? arg[8][0] : 0;
  a007=(a007+a026);
  a001=arg[8]? arg[8][1] : 0;
  a007=(a007+a001);
  a117=arg[8]? arg[8][2] : 0;
  a007=(a007+a117);
  a118=arg[8]? arg[8][3] : 0;
  a007=(a007+a118);
  a119=arg[8]? arg[8][4] : 0;
  a007=(a007+a119);
  a120=arg[8]? arg[8][5] : 0;
  a007=(a007+a120);
  a121=arg[8]? arg[8][6] : 0;
  a007=(a007+a121);
  a122=arg[8]? arg[8][7] : 0;
  a007=(a007+a122);
  a123=arg[8]? arg[8][8] : 0;
  a007=(a007+a123);
  a124=arg[8]? arg[8][9] : 0;
  a007=(a007+a124);
  a125=arg[8]? arg[8][10] : 0;
  a007=(a007+a125);
  a126=arg[8]? arg[8][11] : 0;
  a007=(a007+a126);
  a127=arg[8]? arg[8][12] : 0;
  a007=(a007+a127);
  a128=arg[8]? arg[8][13] : 0;
  a007=(a007+a128);
  a129=arg[8]? arg[8][14] : 0;
  a007=(a007+a129);
  a130=arg[8]? arg[8][15] : 0;
  a007=(a007+a130);
  a131=arg[8]? arg[8][16] : 0;
  a007=(a007+a131);
  a132=arg[8]? arg[8][17] : 0;
  a007=(a007+a132);
  a133=arg[8]? arg[8][18] : 0;
  a007=(a007+a133);
  a134=arg[8]? arg[8][19] : 0;
  a007=(a007+a134);
  a135=arg[8]? arg[8][20] : 0;
  a007=(a007+a135);
  a136=arg[9]? arg[9][0] : 0;
  a007=(a007+a136);
  a137=arg[10]? arg[10][0] : 0;
  a007=(a007+a137);
  a007=casadi_fabs(a007);
  a138=casadi_inf;
  a007=(a007<a138);
  a007=(!a007);
  a138=casadi_nan;
  a007=(a007?a138:0);
  a138=(a006+a007);
  if (res[0]!=0) res[0][0]=a138;
  a138=(a017*a054);
  a139=9.8100000000000005e+00;
  a015=(a139*a015);
  a138=(a138-a015);
  a024=(a024*a039);
  a021=(a022*a021);
  a015=(a024-a021);
  a015=(a035*a015);
  a015=(a138+a015);
  a024=(a016*a024);
  a015=(a015+a024);
  a021=(a016*a021);
  a015=(a015+a021);
  a058=(a017*a058);
  a015=(a015+a058);
  a058=(a015*a043);
  a019=(a028*a019);
  a041=(a041*a039);
  a039=(a019-a041);
  a039=(a016*a039);
  a029=(a018*a029);
  a022=(a022*a037);
  a037=(a029-a022);
  a037=(a016*a037);
  a039=(a039+a037);
  a037=(a019-a029);
  a020=(a139*a020);
  a037=(a037+a020);
  a041=(a041-a029);
  a019=(a019-a022);
  a041=(a041+a019);
  a041=(a035*a041);
  a041=(a037+a041);
  a039=(a039-a041);
  a060=(a060+a061);
  a060=(a017*a060);
  a039=(a039-a060);
  a060=(a039*a049);
  a058=(a058+a060);
  a055=(a055+a056);
  a056=(a055*a051);
  a058=(a058+a056);
  a061=(a061-a063);
  a063=(a061*a048);
  a058=(a058+a063);
  a031=(a031+a040);
  a031=(a031+a036);
  a036=(a031*a062);
  a058=(a058+a036);
  a038=(a038+a042);
  a038=(a038+a044);
  a044=(a038*a065);
  a058=(a058+a044);
  a044=(a057*a066);
  a058=(a058+a044);
  a044=(a028*a008);
  a058=(a058+a044);
  a044=(a011*a028);
  a044=tanh(a044);
  a042=(a044*a002);
  a058=(a058+a042);
  a042=(a067*a054);
  a042=(a042*a073);
  a138=(a138+a042);
  a042=(a073*a138);
  a054=(a071*a054);
  a054=(a054*a070);
  a037=(a037+a054);
  a054=(a037*a070);
  a042=(a042-a054);
  a095=(a067*a095);
  a042=(a042+a095);
  a095=(a075*a099);
  a042=(a042-a095);
  a091=(a091*a082);
  a077=(a086*a077);
  a095=(a091-a077);
  a080=(a080*a101);
  a099=(a076*a099);
  a054=(a080-a099);
  a095=(a095+a054);
  a095=(a035*a095);
  a042=(a042+a095);
  a099=(a099-a077);
  a099=(a016*a099);
  a042=(a042+a099);
  a091=(a091-a080);
  a091=(a016*a091);
  a042=(a042+a091);
  a091=(a071*a070);
  a080=(a091*a073);
  a099=(a067*a073);
  a099=(a017+a099);
  a077=(a099*a070);
  a080=(a080+a077);
  a077=(a112+a109);
  a077=(a080*a077);
  a077=(a042-a077);
  a099=(a099*a073);
  a091=(a091*a070);
  a099=(a099-a091);
  a091=(a099*a107);
  a077=(a077+a091);
  a091=(a077*a094);
  a058=(a058+a091);
  a086=(a086*a093);
  a076=(a076*a098);
  a093=(a086+a076);
  a093=(a016*a093);
  a096=(a096*a101);
  a090=(a090*a082);
  a101=(a096+a090);
  a016=(a016*a101);
  a093=(a093+a016);
  a073=(a073*a037);
  a138=(a138*a070);
  a073=(a073+a138);
  a098=(a075*a098);
  a092=(a092*a082);
  a098=(a098-a092);
  a073=(a073+a098);
  a076=(a076+a096);
  a086=(a086+a090);
  a076=(a076-a086);
  a035=(a035*a076);
  a073=(a073+a035);
  a093=(a093-a073);
  a073=(a106+a103);
  a073=(a073+a089);
  a080=(a080*a073);
  a080=(a093-a080);
  a109=(a110+a109);
  a099=(a099*a109);
  a080=(a080-a099);
  a099=(a080*a102);
  a058=(a058+a099);
  a103=(a103+a106);
  a106=(a103*a085);
  a058=(a058+a106);
  a110=(a110-a112);
  a112=(a110*a105);
  a058=(a058+a112);
  a023=(a023+a087);
  a023=(a023+a046);
  a046=(a023*a111);
  a058=(a058+a046);
  a083=(a083+a079);
  a083=(a083+a084);
  a084=(a083*a114);
  a058=(a058+a084);
  a079=(a089*a104);
  a058=(a058+a079);
  a018=(a018-a028);
  a100=(a100*a018);
  a058=(a058-a100);
  a100=(a058+a007);
  if (res[0]!=0) res[0][1]=a100;
  a107=(a067*a107);
  a042=(a042+a107);
  a107=(a042*a094);
  a109=(a067*a109);
  a093=(a093-a109);
  a109=(a093*a102);
  a107=(a107+a109);
  a107=(a107+a106);
  a107=(a107+a112);
  a107=(a107+a046);
  a107=(a107+a084);
  a107=(a107+a079);
  a079=(a075*a069);
  a107=(a107+a079);
  a079=(a011*a075);
  a079=tanh(a079);
  a084=(a079*a014);
  a107=(a107+a084);
  a081=(a081-a075);
  a072=(a072*a081);
  a107=(a107-a072);
  a072=(a107+a007);
  if (res[0]!=0) res[0][2]=a072;
  a072=(a000*a005);
  a084=(a003*a010);
  a072=(a072+a084);
  a084=(a011*a003);
  a084=tanh(a084);
  a084=(a084*a013);
  a072=(a072+a084);
  a084=sin(a027);
  a027=cos(a027);
  a046=(a003*a027);
  a112=(a017*a025);
  a106=(a046*a112);
  a109=(a033*a000);
  a109=(a109*a084);
  a109=(a106-a109);
  a106=(a106+a109);
  a100=(a084*a106);
  a087=(a033*a084);
  a099=(a025*a046);
  a073=(a000*a084);
  a035=(a073+a099);
  a076=(a099+a035);
  a086=(a087*a076);
  a100=(a100-a086);
  a100=(a100*a043);
  a072=(a072+a100);
  a106=(a027*a106);
  a000=(a000*a027);
  a100=(a003*a084);
  a086=(a025*a100);
  a090=(a000-a086);
  a096=(a090-a086);
  a098=(a087*a096);
  a106=(a106-a098);
  a106=(a106*a049);
  a072=(a072+a106);
  a106=(a090*a027);
  a099=(a084*a099);
  a106=(a106-a099);
  a106=(a106*a051);
  a072=(a072+a106);
  a096=(a084*a096);
  a076=(a027*a076);
  a096=(a096+a076);
  a096=(a096*a048);
  a072=(a072-a096);
  a096=(a046*a100);
  a076=(a053-a096);
  a106=(a027*a076);
  a098=casadi_sq(a025);
  a092=casadi_sq(a046);
  a082=(a098-a092);
  a082=(a084*a082);
  a106=(a106-a082);
  a106=(a106*a062);
  a072=(a072+a106);
  a106=casadi_sq(a100);
  a082=(a106-a098);
  a082=(a027*a082);
  a138=(a053+a096);
  a138=(a084*a138);
  a082=(a082-a138);
  a082=(a082*a065);
  a072=(a072+a082);
  a086=(a086*a027);
  a099=(a099-a086);
  a099=(a099*a066);
  a072=(a072+a099);
  a099=(a067*a027);
  a086=sin(a074);
  a099=(a099*a086);
  a082=(a071*a084);
  a074=cos(a074);
  a082=(a082*a074);
  a099=(a099-a082);
  a099=(a099-a087);
  a087=(a046*a074);
  a082=(a100*a086);
  a087=(a087-a082);
  a082=(a025+a047);
  a138=(a087*a082);
  a070=(a047*a087);
  a037=(a074*a035);
  a016=(a090*a086);
  a037=(a037+a016);
  a070=(a070+a037);
  a037=(a138+a070);
  a037=(a099*a037);
  a016=(a067*a046);
  a016=(a016*a086);
  a101=(a071*a100);
  a101=(a101*a074);
  a016=(a016-a101);
  a033=(a033*a003);
  a033=(a033*a084);
  a016=(a016-a033);
  a003=(a016*a082);
  a101=(a100*a074);
  a091=(a046*a086);
  a101=(a101+a091);
  a091=(a067*a025);
  a091=(a091*a074);
  a091=(a112+a091);
  a095=(a074*a091);
  a054=(a071*a025);
  a054=(a054*a086);
  a036=(a086*a054);
  a095=(a095-a036);
  a036=(a067*a047);
  a095=(a095+a036);
  a040=(a101*a095);
  a063=(a003-a040);
  a040=(a040-a003);
  a063=(a063+a040);
  a040=(a074*a027);
  a003=(a084*a086);
  a040=(a040-a003);
  a063=(a063*a040);
  a037=(a037+a063);
  a063=(a087*a095);
  a054=(a074*a054);
  a091=(a086*a091);
  a054=(a054+a091);
  a091=(a101*a054);
  a003=(a063+a091);
  a056=(a067*a090);
  a056=(a056*a086);
  a060=(a071*a074);
  a060=(a060*a035);
  a056=(a056-a060);
  a109=(a109+a056);
  a056=(a087*a036);
  a109=(a109+a056);
  a003=(a003+a109);
  a056=(a084*a074);
  a060=(a027*a086);
  a056=(a056+a060);
  a003=(a003*a056);
  a037=(a037+a003);
  a037=(a037*a094);
  a072=(a072+a037);
  a090=(a074*a090);
  a035=(a035*a086);
  a090=(a090-a035);
  a035=(a047*a101);
  a090=(a090-a035);
  a035=(a101*a082);
  a037=(a090-a035);
  a099=(a099*a037);
  a091=(a091+a063);
  a109=(a109+a091);
  a109=(a109*a040);
  a099=(a099+a109);
  a099=(a099*a102);
  a072=(a072+a099);
  a099=(a090*a040);
  a109=(a138*a056);
  a099=(a099-a109);
  a099=(a099*a085);
  a072=(a072+a099);
  a037=(a037*a056);
  a099=(a070+a138);
  a099=(a099*a040);
  a037=(a037+a099);
  a037=(a037*a105);
  a072=(a072-a037);
  a037=(a053+a097);
  a099=(a087*a101);
  a091=(a037-a099);
  a063=(a091*a040);
  a003=casadi_sq(a082);
  a060=casadi_sq(a087);
  a041=(a003-a060);
  a041=(a041*a056);
  a063=(a063-a041);
  a063=(a063*a111);
  a072=(a072+a063);
  a063=casadi_sq(a101);
  a041=(a063-a003);
  a041=(a041*a040);
  a019=(a037+a099);
  a019=(a019*a056);
  a041=(a041-a019);
  a041=(a041*a114);
  a072=(a072+a041);
  a040=(a035*a040);
  a109=(a109-a040);
  a109=(a109*a104);
  a072=(a072+a109);
  a109=(a072+a007);
  if (res[1]!=0) res[1][0]=a109;
  a109=(a017*a053);
  a084=(a139*a084);
  a109=(a109-a084);
  a046=(a046*a033);
  a046=(a109+a046);
  a076=(a017*a076);
  a046=(a046+a076);
  a046=(a046*a043);
  a112=(a025*a112);
  a100=(a100*a033);
  a112=(a112-a100);
  a139=(a139*a027);
  a112=(a112-a139);
  a098=(a098+a092);
  a098=(a017*a098);
  a112=(a112-a098);
  a112=(a112*a049);
  a046=(a046+a112);
  a096=(a096*a051);
  a046=(a046+a096);
  a092=(a092-a106);
  a092=(a092*a048);
  a046=(a046+a092);
  a000=(a000*a062);
  a046=(a046+a000);
  a073=(a073*a065);
  a046=(a046-a073);
  a073=(a053*a066);
  a046=(a046+a073);
  a073=(a025*a008);
  a046=(a046+a073);
  a025=(a011*a025);
  a025=tanh(a025);
  a025=(a025*a002);
  a046=(a046+a025);
  a025=(a067*a053);
  a025=(a025*a074);
  a109=(a109+a025);
  a025=(a074*a109);
  a053=(a071*a053);
  a053=(a053*a086);
  a139=(a139+a053);
  a053=(a086*a139);
  a025=(a025-a053);
  a097=(a067*a097);
  a025=(a025+a097);
  a097=(a047*a054);
  a025=(a025-a097);
  a054=(a054*a082);
  a087=(a087*a016);
  a054=(a054-a087);
  a025=(a025+a054);
  a054=(a063+a003);
  a071=(a071*a086);
  a087=(a071*a074);
  a097=(a067*a074);
  a017=(a017+a097);
  a097=(a017*a086);
  a087=(a087+a097);
  a054=(a054*a087);
  a054=(a025-a054);
  a017=(a017*a074);
  a071=(a071*a086);
  a017=(a017-a071);
  a071=(a017*a091);
  a054=(a054+a071);
  a054=(a054*a094);
  a046=(a046+a054);
  a101=(a101*a016);
  a016=(a082*a095);
  a101=(a101+a016);
  a074=(a074*a139);
  a086=(a086*a109);
  a074=(a074+a086);
  a095=(a047*a095);
  a082=(a082*a036);
  a095=(a095-a082);
  a074=(a074+a095);
  a101=(a101-a074);
  a074=(a099+a037);
  a087=(a087*a074);
  a087=(a101-a087);
  a003=(a060+a003);
  a017=(a003*a017);
  a087=(a087-a017);
  a087=(a087*a102);
  a046=(a046+a087);
  a099=(a099*a085);
  a046=(a046+a099);
  a060=(a060-a063);
  a060=(a060*a105);
  a046=(a046+a060);
  a090=(a090+a035);
  a090=(a090*a111);
  a046=(a046+a090);
  a138=(a138-a070);
  a138=(a138*a114);
  a046=(a046+a138);
  a037=(a037*a104);
  a046=(a046+a037);
  a070=(a046+a007);
  if (res[1]!=0) res[1][1]=a070;
  a091=(a067*a091);
  a025=(a025+a091);
  a025=(a025*a094);
  a067=(a067*a003);
  a101=(a101-a067);
  a101=(a101*a102);
  a025=(a025+a101);
  a025=(a025+a099);
  a025=(a025+a060);
  a025=(a025+a090);
  a025=(a025+a138);
  a025=(a025+a037);
  a037=(a047*a069);
  a025=(a025+a037);
  a011=(a011*a047);
  a011=tanh(a011);
  a011=(a011*a014);
  a025=(a025+a011);
  a011=(a025+a007);
  if (res[1]!=0) res[1][2]=a011;
  a011=(a116+a007);
  if (res[2]!=0) res[2][0]=a011;
  a011=(a018+a007);
  if (res[2]!=0) res[2][1]=a011;
  a011=(a081+a007);
  if (res[2]!=0) res[2][2]=a011;
  a137=(a137*a136);
  a026=(a137*a026);
  a004=(a004*a116);
  a026=(a026*a004);
  a005=(a005-a026);
  a026=arg[11]? arg[11][0] : 0;
  a004=(a005<a026);
  a026=(a004?a026:0);
  a004=(!a004);
  a004=(a004?a005:0);
  a026=(a026+a004);
  a026=(a026+a007);
  if (res[3]!=0) res[3][0]=a026;
  a001=(a137*a001);
  a009=(a009*a116);
  a001=(a001*a009);
  a010=(a010-a001);
  a001=arg[11]? arg[11][1] : 0;
  a009=(a010<a001);
  a001=(a009?a001:0);
  a009=(!a009);
  a009=(a009?a010:0);
  a001=(a001+a009);
  a001=(a001+a007);
  if (res[3]!=0) res[3][1]=a001;
  a117=(a137*a117);
  a012=(a012*a116);
  a117=(a117*a012);
  a013=(a013-a117);
  a117=arg[11]? arg[11][2] : 0;
  a012=(a013<a117);
  a117=(a012?a117:0);
  a012=(!a012);
  a012=(a012?a013:0);
  a117=(a117+a012);
  a117=(a117+a007);
  if (res[3]!=0) res[3][2]=a117;
  a118=(a137*a118);
  a032=(a032*a116);
  a015=(a015*a018);
  a032=(a032+a015);
  a118=(a118*a032);
  a043=(a043-a118);
  a118=arg[11]? arg[11][3] : 0;
  a032=(a043<a118);
  a118=(a032?a118:0);
  a032=(!a032);
  a032=(a032?a043:0);
  a118=(a118+a032);
  a118=(a118+a007);
  if (res[3]!=0) res[3][3]=a118;
  a119=(a137*a119);
  a030=(a030*a116);
  a039=(a039*a018);
  a030=(a030+a039);
  a119=(a119*a030);
  a049=(a049-a119);
  a119=arg[11]? arg[11][4] : 0;
  a030=(a049<a119);
  a119=(a030?a119:0);
  a030=(!a030);
  a030=(a030?a049:0);
  a119=(a119+a030);
  a119=(a119+a007);
  if (res[3]!=0) res[3][4]=a119;
  a120=(a137*a120);
  a050=(a050*a116);
  a055=(a055*a018);
  a050=(a050+a055);
  a120=(a120*a050);
  a051=(a051-a120);
  a120=arg[11]? arg[11][5] : 0;
  a050=(a051<a120);
  a120=(a050?a120:0);
  a050=(!a050);
  a050=(a050?a051:0);
  a120=(a120+a050);
  a120=(a120+a007);
  if (res[3]!=0) res[3][5]=a120;
  a121=(a137*a121);
  a052=(a052*a116);
  a061=(a061*a018);
  a052=(a052+a061);
  a121=(a121*a052);
  a048=(a048-a121);
  a121=arg[11]? arg[11][6] : 0;
  a052=(a048<a121);
  a121=(a052?a121:0);
  a052=(!a052);
  a052=(a052?a048:0);
  a121=(a121+a052);
  a121=(a121+a007);
  if (res[3]!=0) res[3][6]=a121;
  a122=(a137*a122);
  a059=(a059*a116);
  a031=(a031*a018);
  a059=(a059+a031);
  a122=(a122*a059);
  a062=(a062-a122);
  a122=arg[11]? arg[11][7] : 0;
  a059=(a062<a122);
  a122=(a059?a122:0);
  a059=(!a059);
  a059=(a059?a062:0);
  a122=(a122+a059);
  a122=(a122+a007);
  if (res[3]!=0) res[3][7]=a122;
  a123=(a137*a123);
  a064=(a064*a116);
  a038=(a038*a018);
  a064=(a064+a038);
  a123=(a123*a064);
  a065=(a065-a123);
  a123=arg[11]? arg[11][8] : 0;
  a064=(a065<a123);
  a123=(a064?a123:0);
  a064=(!a064);
  a064=(a064?a065:0);
  a123=(a123+a064);
  a123=(a123+a007);
  if (res[3]!=0) res[3][8]=a123;
  a124=(a137*a124);
  a045=(a045*a116);
  a057=(a057*a018);
  a045=(a045+a057);
  a124=(a124*a045);
  a066=(a066-a124);
  a124=arg[11]? arg[11][9] : 0;
  a045=(a066<a124);
  a124=(a045?a124:0);
  a045=(!a045);
  a045=(a045?a066:0);
  a124=(a124+a045);
  a124=(a124+a007);
  if (res[3]!=0) res[3][9]=a124;
  a125=(a137*a125);
  a028=(a028*a018);
  a125=(a125*a028);
  a008=(a008-a125);
  a125=arg[11]? arg[11][10] : 0;
  a028=(a008<a125);
  a125=(a028?a125:0);
  a028=(!a028);
  a028=(a028?a008:0);
  a125=(a125+a028);
  a125=(a125+a007);
  if (res[3]!=0) res[3][10]=a125;
  a126=(a137*a126);
  a044=(a044*a018);
  a126=(a126*a044);
  a002=(a002-a126);
  a126=arg[11]? arg[11][11] : 0;
  a044=(a002<a126);
  a126=(a044?a126:0);
  a044=(!a044);
  a044=(a044?a002:0);
  a126=(a126+a044);
  a126=(a126+a007);
  if (res[3]!=0) res[3][11]=a126;
  a127=(a137*a127);
  a078=(a078*a116);
  a077=(a077*a018);
  a078=(a078+a077);
  a042=(a042*a081);
  a078=(a078+a042);
  a127=(a127*a078);
  a094=(a094-a127);
  a127=arg[11]? arg[11][12] : 0;
  a078=(a094<a127);
  a127=(a078?a127:0);
  a078=(!a078);
  a078=(a078?a094:0);
  a127=(a127+a078);
  a127=(a127+a007);
  if (res[3]!=0) res[3][12]=a127;
  a128=(a137*a128);
  a068=(a068*a116);
  a080=(a080*a018);
  a068=(a068+a080);
  a093=(a093*a081);
  a068=(a068+a093);
  a128=(a128*a068);
  a102=(a102-a128);
  a128=arg[11]? arg[11][13] : 0;
  a068=(a102<a128);
  a128=(a068?a128:0);
  a068=(!a068);
  a068=(a068?a102:0);
  a128=(a128+a068);
  a128=(a128+a007);
  if (res[3]!=0) res[3][13]=a128;
  a129=(a137*a129);
  a034=(a034*a116);
  a128=(a103*a018);
  a034=(a034+a128);
  a103=(a103*a081);
  a034=(a034+a103);
  a129=(a129*a034);
  a085=(a085-a129);
  a129=arg[11]? arg[11][14] : 0;
  a034=(a085<a129);
  a129=(a034?a129:0);
  a034=(!a034);
  a034=(a034?a085:0);
  a129=(a129+a034);
  a129=(a129+a007);
  if (res[3]!=0) res[3][14]=a129;
  a130=(a137*a130);
  a088=(a088*a116);
  a129=(a110*a018);
  a088=(a088+a129);
  a110=(a110*a081);
  a088=(a088+a110);
  a130=(a130*a088);
  a105=(a105-a130);
  a130=arg[11]? arg[11][15] : 0;
  a088=(a105<a130);
  a130=(a088?a130:0);
  a088=(!a088);
  a088=(a088?a105:0);
  a130=(a130+a088);
  a130=(a130+a007);
  if (res[3]!=0) res[3][15]=a130;
  a131=(a137*a131);
  a108=(a108*a116);
  a130=(a023*a018);
  a108=(a108+a130);
  a023=(a023*a081);
  a108=(a108+a023);
  a131=(a131*a108);
  a111=(a111-a131);
  a131=arg[11]? arg[11][16] : 0;
  a108=(a111<a131);
  a131=(a108?a131:0);
  a108=(!a108);
  a108=(a108?a111:0);
  a131=(a131+a108);
  a131=(a131+a007);
  if (res[3]!=0) res[3][16]=a131;
  a132=(a137*a132);
  a113=(a113*a116);
  a131=(a083*a018);
  a113=(a113+a131);
  a083=(a083*a081);
  a113=(a113+a083);
  a132=(a132*a113);
  a114=(a114-a132);
  a132=arg[11]? arg[11][17] : 0;
  a113=(a114<a132);
  a132=(a113?a132:0);
  a113=(!a113);
  a113=(a113?a114:0);
  a132=(a132+a113);
  a132=(a132+a007);
  if (res[3]!=0) res[3][17]=a132;
  a133=(a137*a133);
  a115=(a115*a116);
  a018=(a089*a018);
  a115=(a115+a018);
  a089=(a089*a081);
  a115=(a115+a089);
  a133=(a133*a115);
  a104=(a104-a133);
  a133=arg[11]? arg[11][18] : 0;
  a115=(a104<a133);
  a133=(a115?a133:0);
  a115=(!a115);
  a115=(a115?a104:0);
  a133=(a133+a115);
  a133=(a133+a007);
  if (res[3]!=0) res[3][18]=a133;
  a134=(a137*a134);
  a075=(a075*a081);
  a134=(a134*a075);
  a069=(a069-a134);
  a134=arg[11]? arg[11][19] : 0;
  a075=(a069<a134);
  a134=(a075?a134:0);
  a075=(!a075);
  a075=(a075?a069:0);
  a134=(a134+a075);
  a134=(a134+a007);
  if (res[3]!=0) res[3][19]=a134;
  a137=(a137*a135);
  a079=(a079*a081);
  a137=(a137*a079);
  a014=(a014-a137);
  a137=arg[11]? arg[11][20] : 0;
  a079=(a014<a137);
  a137=(a079?a137:0);
  a079=(!a079);
  a079=(a079?a014:0);
  a137=(a137+a079);
  a137=(a137+a007);
  if (res[3]!=0) res[3][20]=a137;
  a072=(a006-a072);
  a072=(a072+a007);
  if (res[4]!=0) res[4][0]=a072;
  a046=(a058-a046);
  a046=(a046+a007);
  if (res[4]!=0) res[4][1]=a046;
  a025=(a107-a025);
  a025=(a025+a007);
  if (res[4]!=0) res[4][2]=a025;
  a025=arg[12]? arg[12][0] : 0;
  a046=(a025<a006);
  a072=(a046?a025:0);
  a046=(!a046);
  a025=(-a025);
  a137=(a006<a025);
  a025=(a137?a025:0);
  a137=(!a137);
  a137=(a137?a006:0);
  a025=(a025+a137);
  a046=(a046?a025:0);
  a072=(a072+a046);
  a072=(a072+a007);
  if (res[5]!=0) res[5][0]=a072;
  a072=arg[12]? arg[12][1] : 0;
  a046=(a072<a058);
  a025=(a046?a072:0);
  a046=(!a046);
  a072=(-a072);
  a137=(a058<a072);
  a072=(a137?a072:0);
  a137=(!a137);
  a137=(a137?a058:0);
  a072=(a072+a137);
  a046=(a046?a072:0);
  a025=(a025+a046);
  a025=(a025+a007);
  if (res[5]!=0) res[5][1]=a025;
  a025=arg[12]? arg[12][2] : 0;
  a046=(a025<a107);
  a072=(a046?a025:0);
  a046=(!a046);
  a025=(-a025);
  a137=(a107<a025);
  a025=(a137?a025:0);
  a137=(!a137);
  a137=(a137?a107:0);
  a025=(a025+a137);
  a046=(a046?a025:0);
  a072=(a072+a046);
  a072=(a072+a007);
  if (res[5]!=0) res[5][2]=a072;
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

/* pdff_step:(q[3],qd[3],q_des[3],qd_des[3],qdd_des[3],a_bar[21],kp[3],kd[3])->(tau_a[3],tau_d[3]) */
static int casadi_f7(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a000, a001, a002, a003, a004, a005, a006, a007, a008, a009, a010, a011;
  casadi_real a012, a013, a014, a015, a016, a017, a018, a019, a020, a021, a022, a023;
  casadi_real a024, a025, a026, a027, a028, a029, a030, a031, a032, a033, a034, a035;
  casadi_real a036, a037, a038, a039, a040, a041, a042, a043, a044, a045, a046, a047;
  casadi_real a048, a049, a050, a051, a052, a053, a054, a055, a056, a057, a058, a059;
  casadi_real a060, a061, a062, a063, a064, a065, a066, a067, a068, a069, a070, a071;
  casadi_real a072, a073, a074, a075, a076, a077, a078, a079, a080, a081, a082, a083;
  casadi_real a084, a085, a086, a087, a088, a089, a090, a091, a092, a093, a094, a095;
  casadi_real a096, a097, a098, a099, a100, a101;
  a000=arg[4]? arg[4][0] : 0;
  a001=arg[6]? arg[6][0] : 0;
  a002=arg[0]? arg[0][0] : 0;
  a003=arg[2]? arg[2][0] : 0;
  a004=(a002-a003);
  a004=(a001*a004);
  a004=(a000-a004);
  a005=arg[7]? arg[7][0] : 0;
  a006=arg[1]? arg[1][0] : 0;
  a007=arg[3]? arg[3][0] : 0;
  a008=(a006-a007);
  a008=(a005*a008);
  a004=(a004-a008);
  a008=arg[5]? arg[5][0] : 0;
  a009=(a004*a008);
  a010=arg[5]? arg[5][1] : 0;
  a011=(a007*a010);
  a009=(a009+a011);
  a012=100.;
  a013=(a012*a007);
  a013=tanh(a013);
  a014=arg[5]? arg[5][2] : 0;
  a013=(a013*a014);
  a009=(a009+a013);
  a015=arg[2]? arg[2][1] : 0;
  a016=sin(a015);
  a017=cos(a015);
  a018=(a007*a017);
  a019=4.5000000000000001e-01;
  a020=arg[3]? arg[3][1] : 0;
  a021=(a019*a020);
  a022=(a018*a021);
  a023=-4.5000000000000001e-01;
  a024=(a023*a004);
  a024=(a024*a016);
  a024=(a022-a024);
  a025=(a022+a024);
  a026=(a016*a025);
  a027=(a023*a016);
  a028=(a020*a018);
  a029=(a004*a016);
  a030=(a029+a028);
  a031=(a028+a030);
  a032=(a027*a031);
  a026=(a026-a032);
  a032=arg[5]? arg[5][3] : 0;
  a026=(a026*a032);
  a009=(a009+a026);
  a025=(a017*a025);
  a004=(a004*a017);
  a026=(a007*a016);
  a033=(a020*a026);
  a034=(a004-a033);
  a035=(a034-a033);
  a036=(a027*a035);
  a025=(a025-a036);
  a036=arg[5]? arg[5][4] : 0;
  a025=(a025*a036);
  a009=(a009+a025);
  a025=(a034*a017);
  a037=(a016*a028);
  a025=(a025-a037);
  a038=arg[5]? arg[5][5] : 0;
  a025=(a025*a038);
  a009=(a009+a025);
  a035=(a016*a035);
  a031=(a017*a031);
  a035=(a035+a031);
  a031=arg[5]? arg[5][6] : 0;
  a035=(a035*a031);
  a009=(a009-a035);
  a035=arg[4]? arg[4][1] : 0;
  a025=arg[6]? arg[6][1] : 0;
  a039=arg[0]? arg[0][1] : 0;
  a040=(a039-a015);
  a040=(a025*a040);
  a040=(a035-a040);
  a041=arg[7]? arg[7][1] : 0;
  a042=arg[1]? arg[1][1] : 0;
  a043=(a042-a020);
  a043=(a041*a043);
  a040=(a040-a043);
  a043=(a018*a026);
  a044=(a040-a043);
  a045=(a017*a044);
  a046=casadi_sq(a020);
  a047=casadi_sq(a018);
  a048=(a046-a047);
  a048=(a016*a048);
  a045=(a045-a048);
  a049=arg[5]? arg[5][7] : 0;
  a045=(a045*a049);
  a009=(a009+a045);
  a045=casadi_sq(a026);
  a050=(a045-a046);
  a050=(a017*a050);
  a051=(a040+a043);
  a051=(a016*a051);
  a051=(a050-a051);
  a052=arg[5]? arg[5][8] : 0;
  a051=(a051*a052);
  a009=(a009+a051);
  a051=(a033*a017);
  a051=(a037-a051);
  a053=arg[5]? arg[5][9] : 0;
  a051=(a051*a053);
  a009=(a009+a051);
  a054=4.7999999999999998e-01;
  a055=(a054*a017);
  a056=arg[2]? arg[2][2] : 0;
  a057=sin(a056);
  a055=(a055*a057);
  a058=-4.7999999999999998e-01;
  a059=(a058*a016);
  a060=cos(a056);
  a059=(a059*a060);
  a055=(a055-a059);
  a055=(a055-a027);
  a059=(a018*a060);
  a061=(a026*a057);
  a059=(a059-a061);
  a061=arg[3]? arg[3][2] : 0;
  a062=(a020+a061);
  a063=(a059*a062);
  a064=(a061*a059);
  a065=(a060*a030);
  a066=(a034*a057);
  a065=(a065+a066);
  a065=(a064+a065);
  a066=(a063+a065);
  a066=(a055*a066);
  a067=(a054*a018);
  a067=(a067*a057);
  a068=(a058*a026);
  a068=(a068*a060);
  a067=(a067-a068);
  a068=(a023*a007);
  a068=(a068*a016);
  a067=(a067-a068);
  a069=(a067*a062);
  a070=(a026*a060);
  a071=(a018*a057);
  a070=(a070+a071);
  a071=(a054*a020);
  a071=(a071*a060);
  a071=(a021+a071);
  a072=(a060*a071);
  a073=(a058*a020);
  a073=(a073*a057);
  a074=(a057*a073);
  a072=(a072-a074);
  a074=(a054*a061);
  a072=(a072+a074);
  a075=(a070*a072);
  a076=(a069-a075);
  a075=(a075-a069);
  a076=(a076+a075);
  a075=(a060*a017);
  a069=(a016*a057);
  a075=(a075-a069);
  a076=(a076*a075);
  a066=(a066+a076);
  a069=(a059*a072);
  a073=(a060*a073);
  a071=(a057*a071);
  a073=(a073+a071);
  a071=(a070*a073);
  a077=(a069+a071);
  a078=(a054*a034);
  a078=(a078*a057);
  a079=(a058*a060);
  a080=(a079*a030);
  a078=(a078-a080);
  a024=(a024+a078);
  a078=(a059*a074);
  a024=(a024+a078);
  a080=(a077+a024);
  a081=(a016*a060);
  a082=(a017*a057);
  a081=(a081+a082);
  a080=(a080*a081);
  a066=(a066+a080);
  a080=arg[5]? arg[5][12] : 0;
  a066=(a066*a080);
  a009=(a009+a066);
  a034=(a060*a034);
  a030=(a030*a057);
  a034=(a034-a030);
  a030=(a061*a070);
  a034=(a034-a030);
  a066=(a070*a062);
  a082=(a034-a066);
  a083=(a055*a082);
  a071=(a071+a069);
  a024=(a024+a071);
  a024=(a024*a075);
  a083=(a083+a024);
  a024=arg[5]? arg[5][13] : 0;
  a083=(a083*a024);
  a009=(a009+a083);
  a083=(a034*a075);
  a069=(a063*a081);
  a083=(a083-a069);
  a084=arg[5]? arg[5][14] : 0;
  a083=(a083*a084);
  a009=(a009+a083);
  a082=(a082*a081);
  a083=(a065+a063);
  a083=(a083*a075);
  a082=(a082+a083);
  a083=arg[5]? arg[5][15] : 0;
  a082=(a082*a083);
  a009=(a009-a082);
  a082=arg[4]? arg[4][2] : 0;
  a085=arg[6]? arg[6][2] : 0;
  a086=arg[0]? arg[0][2] : 0;
  a087=(a086-a056);
  a087=(a085*a087);
  a087=(a082-a087);
  a088=arg[7]? arg[7][2] : 0;
  a089=arg[1]? arg[1][2] : 0;
  a090=(a089-a061);
  a090=(a088*a090);
  a087=(a087-a090);
  a090=(a040+a087);
  a091=(a059*a070);
  a092=(a090-a091);
  a093=(a092*a075);
  a094=casadi_sq(a062);
  a095=casadi_sq(a059);
  a096=(a094-a095);
  a096=(a096*a081);
  a093=(a093-a096);
  a097=arg[5]? arg[5][16] : 0;
  a093=(a093*a097);
  a009=(a009+a093);
  a093=casadi_sq(a070);
  a098=(a093-a094);
  a098=(a098*a075);
  a099=(a090+a091);
  a099=(a099*a081);
  a099=(a098-a099);
  a100=arg[5]? arg[5][17] : 0;
  a099=(a099*a100);
  a009=(a009+a099);
  a099=(a066*a075);
  a099=(a069-a099);
  a101=arg[5]? arg[5][18] : 0;
  a099=(a099*a101);
  a009=(a009+a099);
  a002=(a002+a039);
  a002=(a002+a086);
  a002=(a002+a006);
  a002=(a002+a042);
  a002=(a002+a089);
  a002=(a002+a003);
  a002=(a002+a015);
  a002=(a002+a056);
  a002=(a002+a007);
  a002=(a002+a020);
  a002=(a002+a061);
  a002=(a002+a000);
  a002=(a002+a035);
  a002=(a002+a082);
  a002=(a002+a008);
  a002=(a002+a010);
  a002=(a002+a014);
  a002=(a002+a032);
  a002=(a002+a036);
  a002=(a002+a038);
  a002=(a002+a031);
  a002=(a002+a049);
  a002=(a002+a052);
  a002=(a002+a053);
  a014=arg[5]? arg[5][10] : 0;
  a002=(a002+a014);
  a010=arg[5]? arg[5][11] : 0;
  a002=(a002+a010);
  a002=(a002+a080);
  a002=(a002+a024);
  a002=(a002+a084);
  a002=(a002+a083);
  a002=(a002+a097);
  a002=(a002+a100);
  a002=(a002+a101);
  a007=arg[5]? arg[5][19] : 0;
  a002=(a002+a007);
  a056=arg[5]? arg[5][20] : 0;
  a002=(a002+a056);
  a002=(a002+a001);
  a002=(a002+a025);
  a002=(a002+a085);
  a002=(a002+a005);
  a002=(a002+a041);
  a002=(a002+a088);
  a002=casadi_fabs(a002);
  a088=casadi_inf;
  a002=(a002<a088);
  a002=(!a002);
  a088=casadi_nan;
  a002=(a002?a088:0);
  a009=(a009+a002);
  if (res[0]!=0) res[0][0]=a009;
  a009=(a019*a040);
  a088=9.8100000000000005e+00;
  a041=(a088*a016);
  a009=(a009-a041);
  a018=(a018*a068);
  a005=(a009+a018);
  a044=(a019*a044);
  a005=(a005+a044);
  a005=(a005*a032);
  a021=(a020*a021);
  a026=(a026*a068);
  a021=(a021-a026);
  a088=(a088*a017);
  a021=(a021-a088);
  a046=(a046+a047);
  a046=(a019*a046);
  a021=(a021-a046);
  a021=(a021*a036);
  a005=(a005+a021);
  a046=(a043*a038);
  a005=(a005+a046);
  a047=(a047-a045);
  a047=(a047*a031);
  a005=(a005+a047);
  a004=(a004*a049);
  a005=(a005+a004);
  a029=(a029*a052);
  a005=(a005-a029);
  a029=(a040*a053);
  a005=(a005+a029);
  a014=(a020*a014);
  a005=(a005+a014);
  a020=(a012*a020);
  a020=tanh(a020);
  a020=(a020*a010);
  a005=(a005+a020);
  a010=(a054*a040);
  a010=(a010*a060);
  a009=(a009+a010);
  a010=(a060*a009);
  a040=(a058*a040);
  a040=(a040*a057);
  a040=(a088+a040);
  a029=(a057*a040);
  a010=(a010-a029);
  a087=(a054*a087);
  a010=(a010+a087);
  a087=(a061*a073);
  a010=(a010-a087);
  a073=(a073*a062);
  a059=(a059*a067);
  a073=(a073-a059);
  a010=(a010+a073);
  a059=(a093+a094);
  a029=(a058*a057);
  a004=(a029*a060);
  a045=(a054*a060);
  a045=(a019+a045);
  a026=(a045*a057);
  a004=(a004+a026);
  a059=(a059*a004);
  a026=(a010-a059);
  a045=(a045*a060);
  a029=(a029*a057);
  a045=(a045-a029);
  a029=(a045*a092);
  a026=(a026+a029);
  a026=(a026*a080);
  a005=(a005+a026);
  a070=(a070*a067);
  a067=(a062*a072);
  a070=(a070+a067);
  a040=(a060*a040);
  a009=(a057*a009);
  a040=(a040+a009);
  a072=(a061*a072);
  a062=(a062*a074);
  a072=(a072-a062);
  a040=(a040+a072);
  a040=(a070-a040);
  a062=(a091+a090);
  a062=(a004*a062);
  a062=(a040-a062);
  a094=(a095+a094);
  a074=(a094*a045);
  a062=(a062-a074);
  a062=(a062*a024);
  a005=(a005+a062);
  a062=(a091*a084);
  a005=(a005+a062);
  a095=(a095-a093);
  a095=(a095*a083);
  a005=(a005+a095);
  a034=(a034+a066);
  a034=(a034*a097);
  a005=(a005+a034);
  a065=(a063-a065);
  a065=(a065*a100);
  a005=(a005+a065);
  a090=(a090*a101);
  a005=(a005+a090);
  a005=(a005+a002);
  if (res[0]!=0) res[0][1]=a005;
  a092=(a054*a092);
  a010=(a010+a092);
  a010=(a010*a080);
  a094=(a054*a094);
  a040=(a040-a094);
  a040=(a040*a024);
  a010=(a010+a040);
  a010=(a010+a062);
  a010=(a010+a095);
  a010=(a010+a034);
  a010=(a010+a065);
  a010=(a010+a090);
  a007=(a061*a007);
  a010=(a010+a007);
  a012=(a012*a061);
  a012=tanh(a012);
  a012=(a012*a056);
  a010=(a010+a012);
  a010=(a010+a002);
  if (res[0]!=0) res[0][2]=a010;
  a008=(a000*a008);
  a008=(a008+a011);
  a008=(a008+a013);
  a023=(a023*a000);
  a023=(a023*a016);
  a023=(a022-a023);
  a022=(a022+a023);
  a013=(a016*a022);
  a011=(a000*a016);
  a010=(a011+a028);
  a028=(a028+a010);
  a056=(a027*a028);
  a013=(a013-a056);
  a013=(a013*a032);
  a008=(a008+a013);
  a022=(a017*a022);
  a000=(a000*a017);
  a013=(a000-a033);
  a033=(a013-a033);
  a027=(a027*a033);
  a022=(a022-a027);
  a022=(a022*a036);
  a008=(a008+a022);
  a022=(a013*a017);
  a022=(a022-a037);
  a022=(a022*a038);
  a008=(a008+a022);
  a033=(a016*a033);
  a028=(a017*a028);
  a033=(a033+a028);
  a033=(a033*a031);
  a008=(a008-a033);
  a033=(a035-a043);
  a017=(a017*a033);
  a017=(a017-a048);
  a017=(a017*a049);
  a008=(a008+a017);
  a043=(a035+a043);
  a016=(a016*a043);
  a050=(a050-a016);
  a050=(a050*a052);
  a008=(a008+a050);
  a008=(a008+a051);
  a051=(a060*a010);
  a050=(a013*a057);
  a051=(a051+a050);
  a064=(a064+a051);
  a051=(a063+a064);
  a051=(a055*a051);
  a051=(a051+a076);
  a076=(a054*a013);
  a076=(a076*a057);
  a079=(a079*a010);
  a076=(a076-a079);
  a023=(a023+a076);
  a023=(a023+a078);
  a077=(a077+a023);
  a077=(a077*a081);
  a051=(a051+a077);
  a051=(a051*a080);
  a008=(a008+a051);
  a013=(a060*a013);
  a010=(a010*a057);
  a013=(a013-a010);
  a013=(a013-a030);
  a030=(a013-a066);
  a055=(a055*a030);
  a023=(a023+a071);
  a023=(a023*a075);
  a055=(a055+a023);
  a055=(a055*a024);
  a008=(a008+a055);
  a055=(a013*a075);
  a055=(a055-a069);
  a055=(a055*a084);
  a008=(a008+a055);
  a030=(a030*a081);
  a055=(a064+a063);
  a055=(a055*a075);
  a030=(a030+a055);
  a030=(a030*a083);
  a008=(a008-a030);
  a030=(a035+a082);
  a083=(a030-a091);
  a075=(a083*a075);
  a075=(a075-a096);
  a075=(a075*a097);
  a008=(a008+a075);
  a075=(a030+a091);
  a075=(a075*a081);
  a098=(a098-a075);
  a098=(a098*a100);
  a008=(a008+a098);
  a008=(a008+a099);
  a008=(a008+a002);
  if (res[1]!=0) res[1][0]=a008;
  a008=(a019*a035);
  a008=(a008-a041);
  a018=(a008+a018);
  a019=(a019*a033);
  a018=(a018+a019);
  a018=(a018*a032);
  a018=(a018+a021);
  a018=(a018+a046);
  a018=(a018+a047);
  a000=(a000*a049);
  a018=(a018+a000);
  a011=(a011*a052);
  a018=(a018-a011);
  a053=(a035*a053);
  a018=(a018+a053);
  a018=(a018+a014);
  a018=(a018+a020);
  a020=(a054*a035);
  a020=(a020*a060);
  a008=(a008+a020);
  a020=(a060*a008);
  a058=(a058*a035);
  a058=(a058*a057);
  a088=(a088+a058);
  a058=(a057*a088);
  a020=(a020-a058);
  a082=(a054*a082);
  a020=(a020+a082);
  a020=(a020-a087);
  a020=(a020+a073);
  a059=(a020-a059);
  a045=(a045*a083);
  a059=(a059+a045);
  a059=(a059*a080);
  a018=(a018+a059);
  a060=(a060*a088);
  a057=(a057*a008);
  a060=(a060+a057);
  a060=(a060+a072);
  a070=(a070-a060);
  a091=(a091+a030);
  a004=(a004*a091);
  a004=(a070-a004);
  a004=(a004-a074);
  a004=(a004*a024);
  a018=(a018+a004);
  a018=(a018+a062);
  a018=(a018+a095);
  a013=(a013+a066);
  a013=(a013*a097);
  a018=(a018+a013);
  a063=(a063-a064);
  a063=(a063*a100);
  a018=(a018+a063);
  a030=(a030*a101);
  a018=(a018+a030);
  a018=(a018+a002);
  if (res[1]!=0) res[1][1]=a018;
  a054=(a054*a083);
  a020=(a020+a054);
  a020=(a020*a080);
  a070=(a070-a094);
  a070=(a070*a024);
  a020=(a020+a070);
  a020=(a020+a062);
  a020=(a020+a095);
  a020=(a020+a013);
  a020=(a020+a063);
  a020=(a020+a030);
  a020=(a020+a007);
  a020=(a020+a012);
  a020=(a020+a002);
  if (res[1]!=0) res[1][2]=a020;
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

/* momentum:(q[3],qd[3],a_b[21])->(p[3],beta[3]) */
static int casadi_f8(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem) {
  casadi_real a00, a01, a02, a03, a04, a05, a06, a07, a08, a09, a10, a11;
  casadi_real a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23;
  casadi_real a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34, a35;
  casadi_real a36, a37, a38, a39;
  a00=arg[0]? arg[0][1] : 0;
  a01=cos(a00);
  a02=arg[0]? arg[0][2] : 0;
  a03=cos(a02);
  a04=arg[1]? arg[1][1] : 0;
  a05=arg[1]? arg[1][2] : 0;
  a06=(a04+a05);
  a07=arg[2]? arg[2][16] : 0;
  a08=(a06*a07);
  a09=arg[1]? arg[1][0] : 0;
  a00=sin(a00);
  a10=(a09*a00);
  a11=(a10*a03);
  a12=(a09*a01);
  a02=sin(a02);
  a13=(a12*a02);
  a11=(a11+a13);
  a13=arg[2]? arg[2][15] : 0;
  a14=(a11*a13);
  a08=(a08-a14);
  a14=(a12*a03);
  a15=(a10*a02);
  a14=(a14-a15);
  a15=(2.*a14);
  a16=5.0000000000000000e-01;
  a17=arg[2]? arg[2][14] : 0;
  a17=(a16*a17);
  a15=(a15*a17);
  a08=(a08+a15);
  a15=4.7999999999999998e-01;
  a17=(a15*a12);
  a18=(a17*a02);
  a19=-4.7999999999999998e-01;
  a20=(a19*a10);
  a21=(a20*a03);
  a18=(a18-a21);
  a21=-4.5000000000000001e-01;
  a22=(a21*a09);
  a23=(a22*a00);
  a18=(a18-a23);
  a24=arg[2]? arg[2][13] : 0;
  a25=(a18*a24);
  a08=(a08+a25);
  a25=(a03*a08);
  a26=(a14*a24);
  a27=arg[2]? arg[2][12] : 0;
  a28=(a11*a27);
  a26=(a26+a28);
  a28=(a02*a26);
  a28=(a15*a28);
  a25=(a25+a28);
  a18=(a18*a27);
  a28=arg[2]? arg[2][17] : 0;
  a29=(a06*a28);
  a13=(a14*a13);
  a29=(a29+a13);
  a18=(a18-a29);
  a29=(a02*a18);
  a25=(a25+a29);
  a29=arg[2]? arg[2][7] : 0;
  a13=(a04*a29);
  a25=(a25+a13);
  a13=arg[2]? arg[2][6] : 0;
  a30=(a10*a13);
  a25=(a25-a30);
  a30=(2.*a12);
  a31=arg[2]? arg[2][5] : 0;
  a31=(a16*a31);
  a30=(a30*a31);
  a25=(a25+a30);
  a30=arg[2]? arg[2][4] : 0;
  a31=(a23*a30);
  a25=(a25-a31);
  a31=(a01*a25);
  a32=(a12*a30);
  a32=(a26+a32);
  a33=arg[2]? arg[2][3] : 0;
  a34=(a10*a33);
  a32=(a32+a34);
  a34=(a00*a32);
  a21=(a21*a34);
  a31=(a31-a21);
  a21=(a03*a18);
  a34=(a02*a08);
  a35=(a03*a26);
  a35=(a19*a35);
  a34=(a34+a35);
  a21=(a21-a34);
  a34=arg[2]? arg[2][8] : 0;
  a35=(a04*a34);
  a21=(a21-a35);
  a13=(a12*a13);
  a21=(a21-a13);
  a23=(a23*a33);
  a21=(a21-a23);
  a23=(a00*a21);
  a31=(a31+a23);
  a23=(2.*a09);
  a13=arg[2]? arg[2][0] : 0;
  a13=(a16*a13);
  a23=(a23*a13);
  a31=(a31+a23);
  if (res[0]!=0) res[0][0]=a31;
  a31=(a06*a27);
  a23=(a03*a31);
  a13=(a06*a24);
  a35=(a02*a13);
  a23=(a23-a35);
  a35=(a03*a23);
  a35=(a15*a35);
  a36=(a03*a13);
  a37=(a02*a31);
  a36=(a36+a37);
  a37=(a02*a36);
  a37=(a19*a37);
  a35=(a35-a37);
  a06=(2.*a06);
  a37=arg[2]? arg[2][18] : 0;
  a37=(a16*a37);
  a06=(a06*a37);
  a11=(a11*a28);
  a06=(a06-a11);
  a14=(a14*a07);
  a06=(a06+a14);
  a19=(a19*a04);
  a14=(a19*a02);
  a07=(a03*a14);
  a11=4.5000000000000001e-01;
  a28=(a11*a04);
  a37=(a15*a04);
  a38=(a37*a03);
  a38=(a28+a38);
  a39=(a02*a38);
  a07=(a07+a39);
  a07=(a07*a24);
  a06=(a06-a07);
  a07=(a03*a38);
  a39=(a02*a14);
  a07=(a07-a39);
  a39=(a15*a05);
  a07=(a07+a39);
  a07=(a07*a27);
  a06=(a06+a07);
  a35=(a35+a06);
  a07=(2.*a04);
  a39=arg[2]? arg[2][9] : 0;
  a16=(a16*a39);
  a07=(a07*a16);
  a35=(a35+a07);
  a34=(a10*a34);
  a35=(a35-a34);
  a29=(a12*a29);
  a35=(a35+a29);
  a28=(a28*a33);
  a35=(a35+a28);
  a28=(a04*a33);
  a28=(a23+a28);
  a11=(a11*a28);
  a35=(a35+a11);
  if (res[0]!=0) res[0][1]=a35;
  a15=(a15*a31);
  a15=(a15+a06);
  if (res[0]!=0) res[0][2]=a15;
  a15=arg[2]? arg[2][1] : 0;
  a15=(a09*a15);
  a06=100.;
  a35=(a06*a09);
  a35=tanh(a35);
  a11=arg[2]? arg[2][2] : 0;
  a35=(a35*a11);
  a15=(a15+a35);
  if (res[1]!=0) res[1][0]=a15;
  a15=arg[2]? arg[2][10] : 0;
  a15=(a04*a15);
  a04=(a06*a04);
  a04=tanh(a04);
  a35=arg[2]? arg[2][11] : 0;
  a04=(a04*a35);
  a15=(a15+a04);
  a04=9.8100000000000005e+00;
  a35=(a04*a00);
  a33=(a35*a33);
  a04=(a04*a01);
  a30=(a04*a30);
  a33=(a33+a30);
  a30=(a03*a35);
  a11=(a02*a04);
  a30=(a30+a11);
  a30=(a30*a27);
  a33=(a33+a30);
  a04=(a03*a04);
  a35=(a02*a35);
  a04=(a04-a35);
  a04=(a04*a24);
  a33=(a33+a04);
  a15=(a15-a33);
  a21=(a09*a21);
  a22=(a22*a32);
  a21=(a21-a22);
  a01=(a01*a21);
  a09=(a09*a25);
  a00=(a00*a09);
  a01=(a01-a00);
  a15=(a15-a01);
  if (res[1]!=0) res[1][1]=a15;
  a15=arg[2]? arg[2][19] : 0;
  a15=(a05*a15);
  a06=(a06*a05);
  a06=tanh(a06);
  a05=arg[2]? arg[2][20] : 0;
  a06=(a06*a05);
  a15=(a15+a06);
  a30=(a30+a04);
  a15=(a15-a30);
  a17=(a17*a26);
  a30=(a38*a13);
  a04=(a10*a08);
  a30=(a30+a04);
  a17=(a17-a30);
  a30=(a12*a18);
  a17=(a17+a30);
  a30=(a14*a31);
  a17=(a17-a30);
  a19=(a19*a36);
  a17=(a17-a19);
  a03=(a03*a17);
  a12=(a12*a08);
  a14=(a14*a13);
  a12=(a12-a14);
  a20=(a20*a26);
  a12=(a12-a20);
  a10=(a10*a18);
  a12=(a12+a10);
  a38=(a38*a31);
  a12=(a12+a38);
  a37=(a37*a23);
  a12=(a12+a37);
  a02=(a02*a12);
  a03=(a03-a02);
  a15=(a15-a03);
  if (res[1]!=0) res[1][2]=a15;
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


