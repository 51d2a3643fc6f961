/* Dynamic programming energy management with the boundary-line method
 * (Sundstrom, Ambuhl & Guzzella, "On implementation of dynamic programming
 * for optimal control problems with final state constraints", Oil & Gas Sci.
 * Tech. 65(1), 2010). See dp.h. */
#include "hevsim/dp.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#include <pthread.h>
#include <stdatomic.h>
#endif

#include "control/ems_internal.h"
/* The lane sweep is compiled for AVX2 in its own functions (GCC's target
 * pragma, whatever the build's flags) and chosen at run time (lanes_chosen). */
#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__) && !defined(__clang__)
#define DP_LANES 1
#include <immintrin.h>
#endif

#define INF HUGE_VAL
#define SOC_EPS 1e-12

struct hev_dp {
  int K, N;
  double lo, h, inv_h, soc0, soc_f; /* inv_h = 1 / h: interp_row's cell coordinate */
  double x_top;                      /* N - 1, the top grid point's coordinate */
  int i_top;                         /* N - 2, the top cell */
  double *dt, *t_end;     /* t_end[k]: time at the end of step k (hook lookup); may be NULL */
  int *first, *count;
  hev_dp_ctrl *ctrl;
  hev_dp_battery batt;
  double *E, *R;          /* at the grid points */
  double *J;              /* [(k * 2 + e) * N + i], k = 0..K */
  int *pol;               /* [(k * 2 + e) * N + i], k = 0..K-1 */
  double *bnd, *bndJ;     /* [k * 2 + e] */
  hev_progress progress;  /* of the backward pass */
  double fuel_kg, soc_final;
  int threads;            /* resolved: >= 1 */
  int const_er;           /* E and R do not vary with SOC: the SOC change of a
                             candidate is the same at every grid point */
  double *dsoc;           /* per thread t: [t * stride + e * cmax + c] at the step
                             being swept (const_er); thread blocks a cache line apart */
  int *okc, cmax, stride;
  struct cand *cands;     /* per thread t: [t (2 cmax + 2) + e cmax + m] at the step
                             being swept (E and R varying; 64 bytes between threads) */
  struct pt_cache *pts;   /* per thread: every grid point's pt_of at one dt (E and R varying) */
  int lanes;              /* sweep E and R varying in AVX2 lanes (lanes_chosen) */
  int coarse_points;      /* the coarse solve's points when a band was swept, else 0 */
  int *band_lo, *band_hi; /* [k]: the grid points swept at step k (coarse-to-fine);
                             NULL: all of them */
  hev_dp *coarse;         /* during a banded solve: the coarse solve, whose cost-to-go
                             fills the points outside the band */
  hev_control_hook hook;
};

hev_dp_options hev_dp_options_default(void) {
  return (hev_dp_options){.soc_points = 500, .u_points = 21, .threads = 1, .soc_initial = NAN,
                          .soc_final_min = NAN, .coarse_points = 0, .coarse_band = 4};
}

/* ---- inline Rint ---- */

static void er(const hev_dp_battery *b, double soc, double *E, double *R) {
  double x = soc * (HEV_DP_NT - 1);
  int j = (int)floor(x);
  j = j < 0 ? 0 : j > HEV_DP_NT - 2 ? HEV_DP_NT - 2 : j;
  double f = x - j;
  *E = b->e_V[j] + f * (b->e_V[j + 1] - b->e_V[j]);
  *R = b->r_ohm[j] + f * (b->r_ohm[j + 1] - b->r_ohm[j]);
}

static double minpos(double a, double b) { return a < b ? a : b; }

/* The battery at one SOC for one step: what the SOC step computes before
 * it looks at the candidate's power (E^2 and the charge current's bound),
 * by the same expressions, so a grid point's candidates share them. */
typedef struct pt_batt {
  double soc, E, R, EE, imax_chg;
  double k_dis, k_chg; /* SOC per A over the step: dt / Q, eta dt / Q */
  double inv_2R;       /* 1 / (2 R), 0 without a resistance */
  /* soc_step_pt's tests with their constants taken once: the same
   * comparisons, a limit that is not set (0) as one no value crosses. */
  double i_dis_tol, p_dis_tol, v_min, soc_lo, imax_tol;
} pt_batt;

/* soc_step_pt's bound on a discharge power (INF: no limit). */
static double p_dis_tol_of(const hev_dp_battery *b) {
  return b->p_dis_W > 0 ? b->p_dis_W * (1 + 1e-9) : INF;
}

static pt_batt pt_of(const hev_dp_battery *b, double soc, double E, double R, double dt) {
  double imax = INF, room = (b->soc_max - soc) * b->q_As / (b->eta * dt);
  if (b->i_chg_A > 0) imax = b->i_chg_A;
  if (b->p_chg_W > 0) imax = minpos(imax, 2.0 * b->p_chg_W / (E + sqrt(E * E + 4.0 * R * b->p_chg_W)));
  if (b->v_max_V > 0) imax = minpos(imax, R > 0 ? (b->v_max_V - E) / R : b->v_max_V > E ? INF : 0);
  imax = minpos(imax, room);
  if (imax < 0) imax = 0;
  return (pt_batt){soc, E, R, E * E, imax, dt / b->q_As, b->eta * dt / b->q_As,
                   R > 0 ? 0.5 / R : 0.0,
                   b->i_dis_A > 0 ? b->i_dis_A * (1 + 1e-9) : INF,
                   p_dis_tol_of(b),
                   b->v_min_V > 0 ? b->v_min_V : -INF, b->soc_min - SOC_EPS,
                   imax * (1 + 1e-9) + 1e-12};
}

/* Every grid point's pt_of at one step length dt (NaN: none yet), the
 * fields that depend on the point by field ([f * N + i], the order of
 * PT_FIELDS), and c0 the point 0's (the fields every point shares). */
enum { PT_SOC, PT_E, PT_R, PT_EE, PT_INV_2R, PT_IMAX_CHG, PT_IMAX_TOL, PT_FIELDS };
typedef struct pt_cache {
  double dt, *v;
  pt_batt c0;
} pt_cache;

/* The current drawing mean power p (d = E^2 - 4 R p >= 0): the root
 * (E - sqrt(d)) / (2 R) by a multiplication (the sweep's pairs are bound
 * by the divider); its cancellation for a small |p| costs ~eps E / (2 R) in
 * the current, a fraction of an ulp of the SOC it moves. p / E without a
 * resistance. */
static inline double current(const pt_batt *q, double p, double d) {
  return q->inv_2R > 0 ? (q->E - sqrt(d)) * q->inv_2R : p / q->E;
}

static inline int soc_step_pt(const pt_batt *q, double p, int clamp, double *out) {
  double E = q->E, R = q->R, soc = q->soc;
  if (p >= 0.0) {
    double d = q->EE - 4.0 * R * p;
    if (d < 0.0) return 0;
    double i = current(q, p, d);
    if (i > q->i_dis_tol || p > q->p_dis_tol || E - R * i < q->v_min) return 0;
    double s1 = soc - i * q->k_dis;
    if (s1 < q->soc_lo) return 0;
    *out = s1;
    return 1;
  }
  double i = current(q, p, q->EE - 4.0 * R * p); /* < 0 */
  if (-i > q->imax_tol) {
    if (!clamp) return 0;
    i = -q->imax_chg;
  }
  *out = soc - i * q->k_chg;
  return 1;
}

static int soc_step(const hev_dp_battery *b, double soc, double E, double R, double p, double dt,
                    int clamp, double *out) {
  pt_batt q = pt_of(b, soc, E, R, dt);
  return soc_step_pt(&q, p, clamp, out);
}

int hev_dp_soc_next(const hev_dp_battery *b, double soc, double p_W, double dt_s, int clamp,
                    double *soc_next) {
  double E, R;
  er(b, soc, &E, &R);
  return soc_step(b, soc, E, R, p_W, dt_s, clamp, soc_next);
}

/* ---- cost-to-go ---- */

static double *Jrow(const hev_dp *dp, int k, int e) { return dp->J + ((size_t)k * 2 + (size_t)e) * (size_t)dp->N; }

/* Row (k, e) of the cost-to-go as interp() reads it: hoisted out of the
 * candidate loops of the sweep. */
typedef struct jrow {
  const double *J;
  double b, b_eps, bJ; /* boundary, boundary - SOC_EPS, cost on it */
  int last;            /* k == K: zero on and above the boundary */
  int cell;            /* the last cell i (-1..N-2) whose lower end lo + i h <= b */
} jrow;

/* The cells whose lower end lies at or below b are 0..cell (lo + i h rises
 * with i): the guess from the division, moved to the exact predicate. */
static int boundary_cell(const hev_dp *dp, double b) {
  if (!(dp->lo <= b)) return -1;
  int top = dp->N - 2;
  if (dp->lo + top * dp->h <= b) return top;
  double g = (b - dp->lo) / dp->h;
  int c = g < top ? (int)g : top;
  while (c < top && dp->lo + (c + 1) * dp->h <= b) c++;
  while (c >= 0 && !(dp->lo + c * dp->h <= b)) c--;
  return c;
}

static jrow row_of(const hev_dp *dp, int k, int e) {
  double b = dp->bnd[k * 2 + e];
  return (jrow){Jrow(dp, k, e), b, b - SOC_EPS, dp->bndJ[k * 2 + e], k == dp->K,
                boundary_cell(dp, b)};
}

/* Linear in SOC between grid points, from the boundary inside its cell;
 * INF below the boundary and beyond the grid. The cell index is the
 * truncation of x >= 0 (x < 0 only within SOC_EPS of the bottom: cell 0),
 * which is floor(x) clamped, without the libm call. */
static inline double interp_cell(const hev_dp *dp, const jrow *r, double s);
static inline double interp_row(const hev_dp *dp, const jrow *r, double s) {
  if (!(s >= r->b_eps)) return INF;
  if (r->last) return 0.0;
  return interp_cell(dp, r, s);
}

/* interp_row at s >= r->b_eps of a row that is not the last. */
static inline double interp_cell(const hev_dp *dp, const jrow *r, double s) {
  double x = (s - dp->lo) * dp->inv_h;
  if (x > dp->x_top) {
    if (x > dp->x_top + 1e-9) return INF;
    x = dp->x_top;
  }
  int i = x > 0.0 ? (int)x : 0;
  i = i > dp->i_top ? dp->i_top : i;
  /* 0 <= x - i <= 1 but for x < 0 (within SOC_EPS of the bottom): f = 0 */
  double f = x - i;
  f = f < 0 ? 0 : f;
  double ja = r->J[i], jb = r->J[i + 1];
  if (i <= r->cell) { /* the boundary lies inside this cell: interpolate from it */
    double sa = dp->lo + i * dp->h;
    double sb = sa + dp->h;
    ja = r->bJ;
    f = sb - r->b > 1e-15 ? (s - r->b) / (sb - r->b) : 1.0;
    f = f < 0 ? 0 : f > 1 ? 1 : f;
  }
  /* ja == INF || jb == INF: for every double (NaN, -INF) the same as > DBL_MAX */
  if ((ja > DBL_MAX) | (jb > DBL_MAX)) return f <= 0 ? ja : f >= 1 ? jb : INF;
  return ja + f * (jb - ja);
}

static double interp(const hev_dp *dp, int k, int e, double s) {
  jrow r = row_of(dp, k, e);
  return interp_row(dp, &r, s);
}

static double cand_power(const hev_dp_ctrl *c, int e) {
  return c->batt_W + (e ? 0.0 : c->start_W);
}

/* The best candidate at step k from (s, e), with fuel + cost-to-go; -1 if
 * none. rows: the next step's rows (row_of(dp, k + 1, 0 and 1)). */
static int best_choice_rows(const hev_dp *dp, int k, int e, double s, double E, double R,
                            const jrow rows[2], double *cost, double *s_next) {
  const hev_dp_ctrl *c = dp->ctrl + dp->first[k];
  int n = dp->count[k], arg = -1;
  double best = INF, best_s = s, dt = dp->dt[k];
  pt_batt q = pt_of(&dp->batt, s, E, R, dt); /* the point's part, once for its candidates */
  for (int j = 0; j < n; j++) {
    double s1;
    if (!soc_step_pt(&q, cand_power(&c[j], e), c[j].clamp, &s1)) continue;
    double jn = interp_row(dp, &rows[c[j].engine_on != 0], s1);
    if (jn == INF) continue;
    double v = c[j].fuel_kg + jn;
    if (v < best) best = v, arg = j, best_s = s1;
  }
  if (cost) *cost = best;
  if (s_next) *s_next = best_s;
  return arg;
}

/* A step's candidate as the sweep reads it from engine state e (E and R
 * varying with SOC): its power (cand_power), fuel, next row and clamp, and
 * its index. A discharge beyond the power limit, which soc_step_pt refuses
 * at every SOC, is left out. */
typedef struct cand {
  double p, fuel;
  int on, clamp, j;
} cand;

static int step_cands(const hev_dp *dp, int k, int e, double p_dis_tol, cand *out) {
  const hev_dp_ctrl *c = dp->ctrl + dp->first[k];
  int n = 0;
  for (int j = 0; j < dp->count[k]; j++) {
    double p = cand_power(&c[j], e);
    if (p >= 0.0 && p > p_dis_tol) continue;
    out[n++] = (cand){p, c[j].fuel_kg, c[j].engine_on != 0, c[j].clamp, j};
  }
  return n;
}

/* best_choice_rows over the step's cands (step_cands) for a step before the
 * last: the same candidates in the same order with the same arithmetic. */
static int best_cands(const hev_dp *dp, const pt_batt *q, const cand *cs, int n,
                      const jrow rows[2], double *cost) {
  double best = INF;
  int arg = -1;
  for (int m = 0; m < n; m++) {
    double s1;
    if (!soc_step_pt(q, cs[m].p, cs[m].clamp, &s1)) continue;
    const jrow *r = &rows[cs[m].on];
    if (!(s1 >= r->b_eps)) continue;
    double jn = interp_cell(dp, r, s1);
    if (jn == INF) continue;
    double v = cs[m].fuel + jn;
    if (v < best) best = v, arg = cs[m].j;
  }
  *cost = best;
  return arg;
}

static int best_choice(const hev_dp *dp, int k, int e, double s, double E, double R,
                       double *cost, double *s_next) {
  jrow rows[2] = {row_of(dp, k + 1, 0), row_of(dp, k + 1, 1)};
  return best_choice_rows(dp, k, e, s, E, R, rows, cost, s_next);
}

/* Lower boundary at step k, engine state e: the lowest SOC whose best
 * candidate still reaches the next boundary; its cost follows that line.
 * Reads only step k + 1, writes only *bnd_out and *bndJ_out (every thread
 * computes it for itself: no shared write, no extra barrier). */
static void boundary(const hev_dp *dp, int k, int e, double *bnd_out, double *bndJ_out) {
  const hev_dp_ctrl *c = dp->ctrl + dp->first[k];
  hev_dp_battery open = dp->batt; /* for the iteration: no SOC window */
  open.soc_min = -1.0, open.soc_max = 2.0;
  double best_s = INF, best_J = INF, inf_s = INF;
  jrow rows[2] = {row_of(dp, k + 1, 0), row_of(dp, k + 1, 1)};
  for (int j = 0; j < dp->count[k]; j++) {
    int on = c[j].engine_on != 0;
    double target = dp->bnd[(k + 1) * 2 + on], p = cand_power(&c[j], e), s1 = 0, E, R;
    if (target == INF) continue;
    er(&dp->batt, target, &E, &R);
    double s = target + (p > 0 ? p : dp->batt.eta * p) * dp->dt[k] / (E * dp->batt.q_As);
    /* s = target - dsoc(s): a contraction (dsoc barely depends on s). An
     * iterate below the window goes on from the window's bottom, which is
     * the boundary only if it reaches the target: the first guess takes
     * the charge current as |p| / E, more than a resistance lets through,
     * so a charging step's guess can fall below soc_min while the SOC that
     * reaches the target lies above it (that candidate was dropped: a step
     * with only a braking candidate made every state infeasible and DP
     * found no sequence for half the validation hybrids). */
    for (int it = 0; it < 30; it++) {
      int at_min = s <= dp->batt.soc_min;
      if (at_min) s = dp->batt.soc_min;
      if (!hev_dp_soc_next(&open, s, p, dp->dt[k], 0, &s1)) break;
      double ds = target - s1;
      if (at_min && ds <= 0) break; /* the bottom of the window reaches it */
      s += ds;
      if (fabs(ds) < 1e-14) break;
    }
    if (s < dp->batt.soc_min) s = dp->batt.soc_min;
    if (!(s <= dp->batt.soc_max + SOC_EPS)) continue;
    if (!hev_dp_soc_next(&dp->batt, s, p, dp->dt[k], c[j].clamp, &s1) || s1 < target - 1e-10)
      continue;
    double jn = interp_row(dp, &rows[on], s1);
    if (jn == INF) {
      if (s < inf_s) inf_s = s;
      continue;
    }
    if (s < best_s || (s == best_s && c[j].fuel_kg + jn < best_J))
      best_s = s, best_J = c[j].fuel_kg + jn;
  }
  /* In a band (coarse-to-fine) the next row is INF outside it: with no
     finite candidate the boundary is still where the lowest one starts, at
     a cost not known (INF), not "none" (which would end every state). */
  if (best_s == INF && dp->band_lo) best_s = inf_s;
  *bnd_out = best_s;
  *bndJ_out = best_J;
}

/* Constant E and R: each candidate's SOC change (and whether the current,
 * power and voltage limits allow it) for this step, once. */
static void step_deltas(const hev_dp *dp, int k, double *dsoc, int *okc) {
  hev_dp_battery open = dp->batt;
  open.soc_min = -1.0, open.soc_max = 2.0;
  const hev_dp_ctrl *c = dp->ctrl + dp->first[k];
  for (int e = 0; e < 2; e++)
    for (int j = 0; j < dp->count[k]; j++) {
      double s1 = 0.5;
      int at = e * dp->cmax + j;
      okc[at] = hev_dp_soc_next(&open, 0.5, cand_power(&c[j], e), dp->dt[k], c[j].clamp, &s1);
      dsoc[at] = 0.5 - s1;
    }
}

#define DP_BLOCK 64 /* grid points swept together, candidate by candidate */

/* Grid points i0..i1-1 (at most DP_BLOCK) of row (k, e) with the step's
 * precomputed SOC changes (constant E and R), candidates in the outer loop
 * so each one's next-step row is looked up once: for every point the
 * candidates are still tried in their order with the same arithmetic as one
 * point at a time (the same minimum, the first on a tie). Writes only J and
 * pol at (k, e, i0..i1-1). */
static void sweep_block_const(hev_dp *dp, int k, int e, int i0, int i1, double bnd,
                              const double *dsoc, const int *okc) {
  const hev_dp_ctrl *c = dp->ctrl + dp->first[k];
  const double *ds = dsoc + e * dp->cmax, smin = dp->batt.soc_min - SOC_EPS;
  const double smax = dp->batt.soc_max, smax_eps = smax + SOC_EPS, bnd_eps = bnd - SOC_EPS;
  const int *ok = okc + e * dp->cmax;
  int n = i1 - i0, arg[DP_BLOCK];
  double s[DP_BLOCK], best[DP_BLOCK];
  unsigned char live[DP_BLOCK];
  for (int i = 0; i < n; i++) {
    s[i] = dp->lo + (i0 + i) * dp->h;
    live[i] = s[i] >= bnd_eps;
    best[i] = INF, arg[i] = -1;
  }
  jrow rows[2] = {row_of(dp, k + 1, 0), row_of(dp, k + 1, 1)};
  for (int j = 0; j < dp->count[k]; j++) {
    if (!ok[j]) continue;
    const jrow *r = &rows[c[j].engine_on != 0];
    double dj = ds[j], fuel = c[j].fuel_kg;
    int clamp = c[j].clamp;
    for (int i = 0; i < n; i++) {
      if (!live[i]) continue;
      double s1 = s[i] - dj;
      if (s1 < smin) continue;
      if (s1 > smax_eps) {
        if (!clamp) continue;
        s1 = s[i] > smax ? s[i] : smax;
      }
      double jn = interp_row(dp, r, s1);
      if (jn == INF) continue;
      double v = fuel + jn;
      if (v < best[i]) best[i] = v, arg[i] = j;
    }
  }
  size_t at = ((size_t)k * 2 + (size_t)e) * (size_t)dp->N + (size_t)i0;
  for (int i = 0; i < n; i++) {
    dp->J[at + (size_t)i] = arg[i] >= 0 ? best[i] : INF;
    dp->pol[at + (size_t)i] = arg[i];
  }
}

/* ---- the sweep with E and R varying, DP_VL = 4 grid points at a time,
 * compiled for AVX2 and run where the processor has it (dp->lanes) ----
 * The same candidates in the same order with the same IEEE operations as
 * best_cands one point at a time (sqrt and division are correctly rounded
 * in lanes as in scalars, -std=c11 keeps contraction off); each branch of
 * soc_step_pt and interp_cell becomes a mask and a bit select, so a lane
 * gets the value its point's branch would have given. */
#ifdef DP_LANES
#pragma GCC push_options
#pragma GCC target("avx2")
#define DP_VL 4
typedef int vli __attribute__((vector_size(16)));
typedef double vd __attribute__((vector_size(32)));
typedef long vl __attribute__((vector_size(32))); /* a lane's mask: all ones or 0 */
#define SEL(m, a, b) ((vd)(((vl)(a) & (m)) | ((vl)(b) & ~(m))))
#define DP_VB (DP_BLOCK / DP_VL) /* lane groups of a block */

static inline void lanes_splat(double x, vd *out) { *out = (vd)_mm256_set1_pd(x); }

static inline int lanes_any(const vl *m) { return _mm256_movemask_pd((__m256d)*m) != 0; }

/* J at the lanes' cells iid (whole numbers as doubles) and the next ones:
 * two loads where the four cells follow each other (the common case: the
 * points are a grid step apart and so, nearly, are their next SOCs), else
 * two gathers. The same values either way. */
static inline void lanes_load(const double *J, vd iid, vd *ja, vd *jb) {
  const vd seq = {0.0, 1.0, 2.0, 3.0};
  vd first;
  lanes_splat(iid[0], &first);
  vl run = iid == first + seq;
  if (_mm256_movemask_pd((__m256d)run) == 0xF) {
    const double *at = J + (int)iid[0];
    *ja = (vd)_mm256_loadu_pd(at);
    *jb = (vd)_mm256_loadu_pd(at + 1);
    return;
  }
  vli ii = __builtin_convertvector(iid, vli);
  *ja = (vd)_mm256_i32gather_pd(J, (__m128i)ii, 8);
  *jb = (vd)_mm256_i32gather_pd(J + 1, (__m128i)ii, 8);
}

static inline void lane_sqrt(const vd *d, vd *out) { *out = (vd)_mm256_sqrt_pd((__m256d)*d); }

/* A block's grid points as pt_of gives them, by lanes (the fields that
 * depend on the point; c0 holds the rest, the same at every point; R4 =
 * 4 R, exact), with each point's best so far; g0: the first group with a
 * point on or above the boundary (the others are not swept); all_r: every
 * point has a resistance (current() never divides). p_over: a group's
 * charge power below which every lane's current is beyond the charge bound
 * (lanes_over), and s_over the lanes' next SOC then (the bound's current). */
typedef struct lane_pts {
  vd soc[DP_VB], E[DP_VB], R[DP_VB], R4[DP_VB], EE[DP_VB], inv_2R[DP_VB], imax_chg[DP_VB],
      imax_tol[DP_VB], s_over[DP_VB];
  double p_over[DP_VB];
  vd best[DP_VB];
  vl arg[DP_VB];
  pt_batt c0;
  int g0, all_r;
} lane_pts;

/* The charge power below which soc_step_pt finds the current beyond the
 * bound imax_tol at a point (E, R, inv_2R): the exact power of a current
 * T = imax_tol (1 + 1e-6) + 1e-6 A + 1e-12 E / R, p = -(E T + R T^2). The
 * margins are far above the rounding of the current's root, whose error
 * grows as E / R (E - sqrt(d) cancels for a small R), so every power below
 * it is refused or clamped there as soc_step_pt would. */
static double p_over_of(double E, double R, double inv_2R, double imax_tol) {
  double T = imax_tol * (1 + 1e-6) + 1e-6 + 2e-12 * E * inv_2R;
  return -(E * T + R * T * T);
}

/* The grid's pt_of at step k's dt in c (made when dt changes). */
static void pts_at(const hev_dp *dp, int k, pt_cache *c) {
  double dt = dp->dt[k];
  if (c->dt == dt) return;
  size_t N = (size_t)dp->N;
  for (int i = 0; i < dp->N; i++) {
    pt_batt q = pt_of(&dp->batt, dp->lo + i * dp->h, dp->E[i], dp->R[i], dt);
    double f[PT_FIELDS] = {q.soc, q.E, q.R, q.EE, q.inv_2R, q.imax_chg, q.imax_tol};
    for (int j = 0; j < PT_FIELDS; j++) c->v[(size_t)j * N + (size_t)i] = f[j];
    if (i == 0) c->c0 = q;
  }
  c->dt = dt;
}

/* Points i0..i1-1 (at most DP_BLOCK) from the grid's pt_of (c): the lanes
 * past i1 repeat the last point. */
static void lanes_fill(const hev_dp *dp, const pt_cache *c, int i0, int i1, double bnd, lane_pts *P) {
  const double *v = c->v;
  size_t N = (size_t)dp->N;
  P->g0 = DP_VB, P->all_r = 1, P->c0 = c->c0;
  for (int l = 0; l < DP_BLOCK; l++) {
    size_t i = (size_t)(i0 + l < i1 ? i0 + l : i1 - 1);
    int g = l / DP_VL, a = l % DP_VL;
    P->soc[g][a] = v[PT_SOC * N + i], P->E[g][a] = v[PT_E * N + i], P->R[g][a] = v[PT_R * N + i];
    P->R4[g][a] = 4.0 * P->R[g][a];
    P->EE[g][a] = v[PT_EE * N + i], P->inv_2R[g][a] = v[PT_INV_2R * N + i];
    P->imax_chg[g][a] = v[PT_IMAX_CHG * N + i], P->imax_tol[g][a] = v[PT_IMAX_TOL * N + i];
    P->best[g][a] = INF, P->arg[g][a] = -1;
    if (g < P->g0 && P->soc[g][a] >= bnd - SOC_EPS) P->g0 = g;
    P->all_r &= P->inv_2R[g][a] > 0;
    double po = p_over_of(P->E[g][a], P->R[g][a], P->inv_2R[g][a], P->imax_tol[g][a]);
    P->p_over[g] = a == 0 || po < P->p_over[g] ? po : P->p_over[g];
  }
  for (int g = 0; g < DP_VB; g++) P->s_over[g] = P->soc[g] - (-P->imax_chg[g]) * P->c0.k_chg;
}

/* The constants of a block's sweep as locals (the stores of the groups'
 * best would otherwise make the compiler reload them at every group). */
typedef struct lane_k {
  double lo, h, inv_h, x_top, x_top_eps, i_top;
  double k_dis, k_chg, i_dis_tol, v_min, soc_lo;
  int all_r;
} lane_k;

static lane_k lanes_k(const hev_dp *dp, const lane_pts *P) {
  const pt_batt *c = &P->c0;
  return (lane_k){dp->lo, dp->h, dp->inv_h, dp->x_top, dp->x_top + 1e-9, dp->i_top,
                  c->k_dis, c->k_chg, c->i_dis_tol, c->v_min, c->soc_lo, P->all_r};
}

/* soc_step_pt of power p (a lane's copy of the candidate's) at lane group
 * g: the next SOC and, in *ok, whether the step is allowed; dis: p >= 0. */
__attribute__((always_inline)) static inline vd lanes_soc_next(const lane_pts *P, const lane_k *K, int g,
                                                               vd p, int dis, int clamp, vl *ok) {
  vd E = P->E[g], d = P->EE[g] - P->R4[g] * p, sq, i;
  lane_sqrt(&d, &sq);
  i = (E - sq) * P->inv_2R[g];
  if (!K->all_r) i = SEL(P->inv_2R[g] > 0.0, i, p / E);
  if (dis) {
    vd s1 = P->soc[g] - i * K->k_dis;
    *ok = ~(d < 0.0) & ~(i > K->i_dis_tol) & ~(E - P->R[g] * i < K->v_min) & ~(s1 < K->soc_lo);
    return s1;
  }
  vl over = -i > P->imax_tol[g];
  *ok = clamp ? over | ~over : ~over;
  i = SEL(over, -P->imax_chg[g], i);
  return P->soc[g] - i * K->k_chg;
}

/* Row r as lanes_cost reads it, taken once per candidate. */
typedef struct lane_row {
  const double *J;
  double b, b_eps, bJ, cell; /* cell: r->cell as a double */
} lane_row;

/* interp_cell of row r at s1 in the lanes where *ok (the others' values are
 * not used: their cell is clamped into the row); *ok gets the row's mask
 * (an INF cost needs none: fuel + INF is never below a best). The cell is
 * interp_cell's int as a double: trunc(x) clamped to 0..i_top is the int
 * of x clamped to 0..x_top (NaN: 0), computed beside x's clamp. */
__attribute__((always_inline)) static inline vd lanes_cost(const lane_k *K, const lane_row *r, vd s1,
                                                           int clear, vl *ok) {
  vd x = (s1 - K->lo) * K->inv_h, zero, one, top, itop, inf_v, ja, jb;
  lanes_splat(0.0, &zero), lanes_splat(1.0, &one), lanes_splat(K->x_top, &top);
  lanes_splat(K->i_top, &itop), lanes_splat(INF, &inf_v);
  vl m = (s1 >= r->b_eps) & ~(x > K->x_top_eps);
  vd t = (vd)_mm256_round_pd((__m256d)x, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
  t = (vd)_mm256_max_pd((__m256d)t, (__m256d)zero); /* 0 for NaN, -0 and below */
  vd iid = (vd)_mm256_min_pd((__m256d)t, (__m256d)itop);
  x = SEL(x > K->x_top, top, x);
  vd f = x - iid;
  f = SEL(f < 0.0, zero, f);
  lanes_load(r->J, iid, &ja, &jb);
  if (clear) { /* no lane's cell holds the boundary or an INF (lanes_cand) */
    *ok &= m;
    return ja + f * (jb - ja);
  }
  vl inb = iid <= r->cell;
  if (lanes_any(&inb)) { /* the boundary inside the cell: interpolate from it */
    vd sb = K->lo + iid * K->h + K->h, den = sb - r->b, bj;
    vd fb = SEL(den > 1e-15, (s1 - r->b) / den, one);
    fb = SEL(fb < 0.0, zero, fb);
    fb = SEL(fb > 1.0, one, fb);
    lanes_splat(r->bJ, &bj);
    ja = SEL(inb, bj, ja);
    f = SEL(inb, fb, f);
  }
  vl inf = (ja > DBL_MAX) | (jb > DBL_MAX);
  vd jn = ja + f * (jb - ja);
  if (lanes_any(&inf)) {
    vd spec = SEL(f <= 0.0, ja, SEL(f >= 1.0, jb, inf_v));
    jn = SEL(inf, spec, jn);
  }
  *ok &= m;
  return jn;
}

/* A block's costs at s_over by row and group (made when first asked). */
typedef struct lane_over {
  vd jn[2][DP_VB];
  vl ok[2][DP_VB];
  unsigned char have[2][DP_VB];
} lane_over;

/* lanes_cost at group g's s_over on row r (on: its index): where a clamped
 * charge has every lane beyond the bound, the same for every such
 * candidate of the step. */
static inline vd lanes_over(const lane_pts *P, const lane_k *K, const lane_row *r, int on, int g,
                            lane_over *O, vl *ok) {
  if (!O->have[on][g]) {
    vl m = (vl)_mm256_set1_epi64x(-1);
    O->jn[on][g] = lanes_cost(K, r, P->s_over[g], 0, &m);
    O->ok[on][g] = m, O->have[on][g] = 1;
  }
  *ok = O->ok[on][g];
  return O->jn[on][g];
}

/* Candidate m at lane group g of P (lanes_cand's body; clear: see there). */
__attribute__((always_inline)) static inline void lanes_try(const lane_pts *P, const lane_k *K, int g,
                                                            const lane_row *r, int on, const cand *m,
                                                            vd p, vd fuel, vl jj, int dis, int clear,
                                                            lane_over *O, vd *best, vl *arg) {
  vl ok;
  vd v;
  if (!dis && m->p < P->p_over[g]) {
    if (!m->clamp) return;
    v = fuel + lanes_over(P, K, r, on, g, O, &ok);
  } else {
    vd s1 = lanes_soc_next(P, K, g, p, dis, m->clamp, &ok);
    v = fuel + lanes_cost(K, r, s1, clear, &ok);
  }
  vl upd = ok & (v < best[g]);
  best[g] = SEL(upd, v, best[g]);
  arg[g] = (arg[g] & ~upd) | (jj & upd);
}

/* Candidate m at lane groups g0..ng-1 of P, row r0 (index on): its cost
 * and index where it is allowed and below the group's best (the candidates
 * come in their order: the first of equal costs is kept, as best_cands
 * keeps it). A charge below a group's p_over is beyond the bound in every
 * lane: refused there, or (clamp) at s_over's cost. A charge's next SOC is
 * at or above its point's, so from group g_clear on (dis: none) its cells
 * lie above the row's boundary cell and its last INF (sweep_block_var):
 * lanes_cost without those tests. */
__attribute__((always_inline)) static inline void lanes_cand(const lane_pts *P, const lane_k *K, int g0,
                                                             int ng, int g_clear, const jrow *r0,
                                                             int on, const cand *m, int dis,
                                                             lane_over *O, vd *best, vl *arg) {
  lane_row r = {r0->J, r0->b, r0->b_eps, r0->bJ, r0->cell};
  vd p, fuel;
  vl jj;
  lanes_splat(m->p, &p), lanes_splat(m->fuel, &fuel);
  for (int l = 0; l < DP_VL; l++) jj[l] = m->j;
  int gc = dis || g_clear > ng ? ng : g_clear < g0 ? g0 : g_clear;
  for (int g = g0; g < gc; g++) lanes_try(P, K, g, &r, on, m, p, fuel, jj, dis, 0, O, best, arg);
  for (int g = gc; g < ng; g++) lanes_try(P, K, g, &r, on, m, p, fuel, jj, dis, 1, O, best, arg);
}

/* Grid points i0..i1-1 of row (k, e), a step before the last, E and R
 * varying: the n candidates cs outside, in their order, lane groups
 * inside; clear_pt: the next rows' clear_from. Writes only J and pol at
 * (k, e, i0..i1-1). */
static void sweep_block_var(hev_dp *dp, int k, int e, int i0, int i1, double bnd,
                            const jrow rows[2], const int clear_pt[2], const cand *cs, int n,
                            const pt_cache *pc) {
  lane_pts P;
  lane_over O;
  lanes_fill(dp, pc, i0, i1, bnd, &P);
  memset(O.have, 0, sizeof O.have);
  const lane_k K = lanes_k(dp, &P);
  int ng = (i1 - i0 + DP_VL - 1) / DP_VL, g0 = P.g0, gc[2];
  for (int r = 0; r < 2; r++) /* the first group whose first point is at or above clear_pt */
    gc[r] = clear_pt[r] <= i0 ? 0 : (clear_pt[r] - i0 + DP_VL - 1) / DP_VL;
  for (int j = 0; j < n; j++) {
    int on = cs[j].on;
    if (cs[j].p >= 0.0) lanes_cand(&P, &K, g0, ng, gc[on], &rows[on], on, &cs[j], 1, &O, P.best, P.arg);
    else lanes_cand(&P, &K, g0, ng, gc[on], &rows[on], on, &cs[j], 0, &O, P.best, P.arg);
  }
  size_t at = ((size_t)k * 2 + (size_t)e) * (size_t)dp->N + (size_t)i0;
  for (int l = 0; l < i1 - i0; l++) {
    int arg = (int)P.arg[l / DP_VL][l % DP_VL];
    if (!(dp->lo + (i0 + l) * dp->h >= bnd - SOC_EPS)) arg = -1;
    dp->J[at + (size_t)l] = arg >= 0 ? P.best[l / DP_VL][l % DP_VL] : INF;
    dp->pol[at + (size_t)l] = arg;
  }
}
#pragma GCC pop_options
#endif /* DP_LANES */

/* The AVX2 lanes where the processor has them, unless the environment's
 * HEVSIM_DP_SCALAR is set to anything but "" or "0" (the scalar fallback,
 * for tests and comparisons). Both give the same tables bit for bit. */
static int lanes_chosen(void) {
#ifdef DP_LANES
  const char *s = getenv("HEVSIM_DP_SCALAR");
  return __builtin_cpu_supports("avx2") && !(s && *s && strcmp(s, "0") != 0);
#else
  return 0;
#endif
}

/* Grid point i of row (k, e); bnd: this step's boundary for e (E and R
 * varying with SOC). Writes only J and pol at (k, e, i). */
static void sweep_row(hev_dp *dp, int k, int e, int i, double bnd, const jrow rows[2],
                      const cand *cs, int n) {
  size_t at = ((size_t)k * 2 + (size_t)e) * (size_t)dp->N + (size_t)i;
  double s = dp->lo + i * dp->h, cost = INF;
  int arg = -1;
  if (s >= bnd - SOC_EPS && rows[0].last)
    arg = best_choice_rows(dp, k, e, s, dp->E[i], dp->R[i], rows, &cost, NULL);
  else if (s >= bnd - SOC_EPS) {
    pt_batt q = pt_of(&dp->batt, s, dp->E[i], dp->R[i], dp->dt[k]);
    arg = best_cands(dp, &q, cs, n, rows, &cost);
  }
  dp->J[at] = arg >= 0 ? cost : INF;
  dp->pol[at] = arg;
}

#ifdef _OPENMP
/* The per-step barrier: spin briefly (on an idle machine the threads arrive
 * within microseconds of each other), then sleep on a condition variable.
 * libgomp's own barrier spins far longer by default (OMP_WAIT_POLICY unset)
 * and on a loaded machine a thread whose partner was preempted burns its
 * core spinning, which delays the partner further: measured on the shared
 * 2-core box, 80 % of a 2-thread DP's samples sat in libgomp's spin loop. A
 * sleeping waiter leaves its core to the preempted partner. */
typedef struct step_barrier {
  atomic_int arrived;
  atomic_uint generation;
  int n;
  pthread_mutex_t m;
  pthread_cond_t cv;
} step_barrier;

#define BARRIER_SPIN 4000

static void cpu_relax(void) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

static void barrier_wait(step_barrier *b) {
  unsigned g = atomic_load_explicit(&b->generation, memory_order_acquire);
  if (atomic_fetch_add_explicit(&b->arrived, 1, memory_order_acq_rel) == b->n - 1) {
    atomic_store_explicit(&b->arrived, 0, memory_order_relaxed);
    pthread_mutex_lock(&b->m);
    atomic_store_explicit(&b->generation, g + 1, memory_order_release);
    pthread_cond_broadcast(&b->cv);
    pthread_mutex_unlock(&b->m);
    return;
  }
  for (int i = 0; i < BARRIER_SPIN; i++) {
    if (atomic_load_explicit(&b->generation, memory_order_acquire) != g) return;
    cpu_relax();
  }
  pthread_mutex_lock(&b->m);
  while (atomic_load_explicit(&b->generation, memory_order_acquire) == g) pthread_cond_wait(&b->cv, &b->m);
  pthread_mutex_unlock(&b->m);
}
#endif

/* Coarse-to-fine: the grid points of row k outside the band take the
 * coarse solve's cost-to-go at their SOC and no policy (-1). INF there
 * instead would erode the band: interpolation needs both ends of a cell,
 * so on every step whose candidates all move the SOC one way (a stop) the
 * band's edge point on that side would turn infeasible, and a 20 s stop
 * takes 20 fine points off (measured: sonata-hybrid UDDS, 1000 points,
 * a 40-point band around a 200-point path ran empty at t = 1013 s). */
static void fill_outside(hev_dp *dp, int k, int blo, int bhi) {
  for (int e = 0; e < 2; e++) {
    size_t at = ((size_t)k * 2 + (size_t)e) * (size_t)dp->N;
    jrow r = row_of(dp->coarse, k, e);
    for (int i = 0; i < dp->N; i++)
      if (i < blo || i > bhi) {
        dp->J[at + (size_t)i] = interp_row(dp->coarse, &r, dp->lo + i * dp->h);
        dp->pol[at + (size_t)i] = -1;
      }
  }
}

#ifdef DP_VL
/* The first grid point from which a charge (its next SOC at or above its
 * point's, so its cell at or above the point's index less one: the
 * coordinate's rounding) finds neither the boundary cell of row r nor an
 * INF (or NaN) in its cell's two ends: the last such index + 2. */
static int clear_from(const hev_dp *dp, const jrow *r) {
  int last = r->cell;
  for (int i = dp->N - 1; i > last; i--)
    if (!(r->J[i] <= DBL_MAX)) {
      last = i;
      break;
    }
  return last + 2;
}
#endif

/* Step k's grid points blo..bhi of both rows, E and R varying, thread t's
 * share (inside the parallel region; b: the step's boundaries): four
 * points at a time with dp->lanes (before the last step), else one (two
 * SSE2 lanes were slower than the scalar branches). */
static void sweep_var(hev_dp *dp, int k, int t, int blo, int bhi, const double b[2]) {
  int nb = bhi - blo + 1; /* points per row (band) */
  jrow rows[2] = {row_of(dp, k + 1, 0), row_of(dp, k + 1, 1)};
  cand *cs = dp->cands + (size_t)t * (2 * (size_t)dp->cmax + 2);
  double p_dis_tol = p_dis_tol_of(&dp->batt);
  int nc[2] = {step_cands(dp, k, 0, p_dis_tol, cs), step_cands(dp, k, 1, p_dis_tol, cs + dp->cmax)};
#ifdef DP_VL
  if (dp->lanes && !rows[0].last) {
    int nbk = (nb + DP_BLOCK - 1) / DP_BLOCK; /* blocks per row (band) */
    int clear[2] = {clear_from(dp, &rows[0]), clear_from(dp, &rows[1])};
    pts_at(dp, k, &dp->pts[t]);
#pragma omp for schedule(static) nowait
    for (int q = 0; q < 2 * nbk; q++) {
      int e = q / nbk, i0 = blo + (q % nbk) * DP_BLOCK;
      int i1 = i0 + DP_BLOCK <= bhi ? i0 + DP_BLOCK : bhi + 1;
      sweep_block_var(dp, k, e, i0, i1, b[e], rows, clear, cs + e * dp->cmax, nc[e], &dp->pts[t]);
    }
    return;
  }
#endif
#pragma omp for schedule(static) nowait
  for (int i = 0; i < 2 * nb; i++)
    sweep_row(dp, k, i / nb, blo + i % nb, b[i / nb], rows, cs + (i / nb) * dp->cmax, nc[i / nb]);
}

/* The backward sweep. One parallel region for the whole cycle (threads start
 * once) and one barrier per time step: each thread computes the step's two
 * boundaries and SOC changes itself (cheap: candidates x a few iterations,
 * against 2 N x candidates interpolations of the sweep) into its own scratch,
 * sweeps a fixed contiguous block of the 2 N grid points (static schedule,
 * nowait), and thread 0 stores the boundaries, which nobody reads before the
 * barrier. Every value is computed by the same code from the same inputs as
 * on one thread, so the tables are bit-identical for any thread count. */
static void solve(hev_dp *dp) {
  int K = dp->K, N = dp->N;
  for (int e = 0; e < 2; e++) {
    double *J = Jrow(dp, K, e);
    for (int i = 0; i < N; i++) J[i] = dp->lo + i * dp->h >= dp->soc_f - SOC_EPS ? 0.0 : INF;
    dp->bnd[K * 2 + e] = dp->soc_f;
    dp->bndJ[K * 2 + e] = 0.0;
  }
#ifdef _OPENMP
  step_barrier bar = {.n = 0};
  atomic_init(&bar.arrived, 0);
  atomic_init(&bar.generation, 0u);
  pthread_mutex_init(&bar.m, NULL);
  pthread_cond_init(&bar.cv, NULL);
#endif
#pragma omp parallel num_threads(dp->threads)
  {
    int t = 0;
#ifdef _OPENMP
    t = omp_get_thread_num();
#pragma omp single
    bar.n = omp_get_num_threads();
#endif
    double *dsoc = dp->dsoc + (size_t)t * (size_t)dp->stride;
    int *okc = dp->okc + (size_t)t * (size_t)dp->stride;
    for (int k = K - 1; k >= 0; k--) {
      double b[2], bj[2];
      int blo = dp->band_lo ? dp->band_lo[k] : 0, bhi = dp->band_lo ? dp->band_hi[k] : N - 1;
      boundary(dp, k, 0, &b[0], &bj[0]);
      boundary(dp, k, 1, &b[1], &bj[1]);
      if (dp->const_er) step_deltas(dp, k, dsoc, okc);
      if (t == 0) {
        for (int e = 0; e < 2; e++) dp->bnd[k * 2 + e] = b[e], dp->bndJ[k * 2 + e] = bj[e];
        if ((K - k) % 256 == 0) hev_progress_report(&dp->progress, "dp: backward pass", K - k, K);
        if (dp->band_lo) fill_outside(dp, k, blo, bhi);
      }
      if (dp->const_er) {
        int nb = (bhi - blo + DP_BLOCK) / DP_BLOCK; /* blocks per row (band) */
#pragma omp for schedule(static) nowait
        for (int q = 0; q < 2 * nb; q++) {
          int e = q / nb, i0 = blo + (q % nb) * DP_BLOCK;
          int i1 = i0 + DP_BLOCK <= bhi ? i0 + DP_BLOCK : bhi + 1;
          sweep_block_const(dp, k, e, i0, i1, b[e], dsoc, okc);
        }
      } else {
        sweep_var(dp, k, t, blo, bhi, b);
      }
#ifdef _OPENMP
      barrier_wait(&bar);
#endif
    }
  }
#ifdef _OPENMP
  pthread_mutex_destroy(&bar.m);
  pthread_cond_destroy(&bar.cv);
#endif
}

double hev_dp_path(const hev_dp *dp, double *soc, int *choice) {
  double s = dp->soc0, fuel = 0.0;
  int e = 0;
  if (soc) soc[0] = s;
  for (int k = 0; k < dp->K; k++) {
    double E, R, s1;
    er(&dp->batt, s, &E, &R);
    int c = best_choice(dp, k, e, s, E, R, NULL, &s1);
    if (choice) choice[k] = c;
    if (c < 0) return INF;
    const hev_dp_ctrl *x = dp->ctrl + dp->first[k] + c;
    fuel += x->fuel_kg;
    e = x->engine_on != 0;
    s = s1;
    if (soc) soc[k + 1] = s;
  }
  return fuel;
}

/* ---- the hook ---- */

static int step_of(const hev_dp *dp, double t_s) {
  if (!dp->t_end) return -1;
  int lo = 0, hi = dp->K - 1;
  while (lo <= hi) {
    int m = (lo + hi) / 2;
    double t = dp->t_end[m];
    if (fabs(t - t_s) <= 1e-9 * (1.0 + fabs(t))) return m;
    if (t < t_s) lo = m + 1; else hi = m - 1;
  }
  return -1;
}

static int dp_choose(void *ctx, const hev_powertrain_ops *ops, void *pt, const hev_demand *d,
                     double soc, int engine_on, hev_control *u) {
  (void)ops, (void)pt;
  const hev_dp *dp = ctx;
  int k = step_of(dp, d->t_s);
  if (k < 0) return 1;
  double E, R;
  er(&dp->batt, soc, &E, &R);
  int c = best_choice(dp, k, engine_on != 0, soc, E, R, NULL, NULL);
  if (c < 0) return 1;
  *u = dp->ctrl[dp->first[k] + c].u;
  return 0;
}

const hev_control_hook *hev_dp_hook(hev_dp *dp) { return &dp->hook; }

int hev__dp_set_times(hev_dp *dp, const hev_cycle *c);
int hev__dp_set_times(hev_dp *dp, const hev_cycle *c) {
  free(dp->t_end);
  dp->t_end = malloc((size_t)dp->K * sizeof *dp->t_end);
  if (!dp->t_end) return HEV_ENOMEM;
  for (int k = 0; k < dp->K && k + 1 < c->n; k++) dp->t_end[k] = c->time_s[k + 1];
  return HEV_OK;
}

/* ---- construction ---- */

void hev_dp_free(hev_dp *dp) {
  if (!dp) return;
  free(dp->dt);
  free(dp->t_end);
  free(dp->first);
  free(dp->count);
  free(dp->ctrl);
  free(dp->E);
  free(dp->R);
  free(dp->J);
  free(dp->pol);
  free(dp->bnd);
  free(dp->bndJ);
  free(dp->dsoc);
  free(dp->okc);
  free(dp->cands);
  for (int t = 0; dp->pts && t < dp->threads; t++) free(dp->pts[t].v);
  free(dp->pts);
  free(dp->band_lo);
  free(dp->band_hi);
  hev_dp_free(dp->coarse);
  free(dp);
}

static int check_options(const hev_dp_options *o, hev_err *e) {
  if (o->soc_points < 3 || o->soc_points > 100000)
    return hev_error_set(e, HEV_EINVAL, "dp: soc_points %d must be 3..100000", o->soc_points);
  if (o->u_points < 2 || o->u_points > 1000)
    return hev_error_set(e, HEV_EINVAL, "dp: u_points %d must be 2..1000", o->u_points);
  if (o->threads < 0 || o->threads > 1024)
    return hev_error_set(e, HEV_EINVAL, "dp: threads %d must be 0 (all) .. 1024", o->threads);
  if (o->coarse_points != 0 && (o->coarse_points < 3 || o->coarse_points >= o->soc_points))
    return hev_error_set(e, HEV_EINVAL, "dp: coarse_points %d must be 0 (off) or 3..%d (below soc_points)",
                         o->coarse_points, o->soc_points - 1);
  if (o->coarse_points && o->coarse_band < 1)
    return hev_error_set(e, HEV_EINVAL, "dp: coarse_band %d must be >= 1 coarse cells", o->coarse_band);
  return HEV_OK;
}

/* The grid's bytes against half the machine's memory, before allocating: a
 * grid that will not fit is refused with its size, never left to swap or to
 * the OOM killer. */
static int check_grid_memory(const hev_dp *dp, hev_err *e) {
  double K = dp->K, N = dp->N;
  double bytes = (K + 1) * 2 * N * sizeof *dp->J + K * 2 * N * sizeof *dp->pol + 2 * N * sizeof(double);
  long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  double budget = pages > 0 && page > 0 ? 0.5 * (double)pages * (double)page : 8e9;
  if (bytes <= budget) return HEV_OK;
  return hev_error_set(e, HEV_ENOMEM, "dp: a %d-step x %d-point SOC grid needs %.1f GB, more than half of "
                       "this machine's %.1f GB: use fewer points (--grid)", dp->K, dp->N, bytes / 1e9,
                       2 * budget / 1e9);
}

static int alloc_grid(hev_dp *dp, hev_err *e) {
  int mem = check_grid_memory(dp, e);
  if (mem) return mem;
  size_t K = (size_t)dp->K, N = (size_t)dp->N;
  dp->E = malloc(N * sizeof *dp->E);
  dp->R = malloc(N * sizeof *dp->R);
  dp->J = malloc((K + 1) * 2 * N * sizeof *dp->J);
  dp->pol = malloc(K * 2 * N * sizeof *dp->pol);
  dp->bnd = malloc((K + 1) * 2 * sizeof *dp->bnd);
  dp->bndJ = malloc((K + 1) * 2 * sizeof *dp->bndJ);
  dp->cmax = 1;
  for (size_t k = 0; k < K; k++)
    if (dp->count[k] > dp->cmax) dp->cmax = dp->count[k];
  dp->stride = (2 * dp->cmax + 15) / 16 * 16 + 16; /* a cache line between threads */
  size_t scratch = (size_t)dp->threads * (size_t)dp->stride;
  dp->dsoc = malloc(scratch * sizeof *dp->dsoc);
  dp->okc = malloc(scratch * sizeof *dp->okc);
  dp->cands = malloc((size_t)dp->threads * (2 * (size_t)dp->cmax + 2) * sizeof *dp->cands);
  if (!dp->E || !dp->R || !dp->J || !dp->pol || !dp->bnd || !dp->bndJ || !dp->dsoc || !dp->okc ||
      !dp->cands)
    return hev_error_set(e, HEV_ENOMEM, "dp: out of memory for a %d x %d grid", dp->K, dp->N);
#ifdef DP_VL
  if (!dp->lanes) return HEV_OK;
  dp->pts = calloc((size_t)dp->threads, sizeof *dp->pts);
  for (int t = 0; dp->pts && t < dp->threads; t++) {
    dp->pts[t].dt = NAN;
    dp->pts[t].v = malloc(PT_FIELDS * N * sizeof *dp->pts[t].v);
    if (!dp->pts[t].v) return hev_error_set(e, HEV_ENOMEM, "dp: out of memory for a %d x %d grid", dp->K, dp->N);
  }
  if (!dp->pts) return hev_error_set(e, HEV_ENOMEM, "dp: out of memory for a %d x %d grid", dp->K, dp->N);
#endif
  return HEV_OK;
}

static int copy_problem(hev_dp *dp, const hev_dp_problem *p, hev_err *e) {
  size_t K = (size_t)p->steps, nc = 0;
  for (size_t k = 0; k < K; k++) {
    if (p->count[k] < 1 || p->first[k] < 0)
      return hev_error_set(e, HEV_EINVAL, "dp: step %zu has no candidate", k);
    if ((size_t)(p->first[k] + p->count[k]) > nc) nc = (size_t)(p->first[k] + p->count[k]);
  }
  dp->dt = malloc(K * sizeof *dp->dt);
  dp->first = malloc(K * sizeof *dp->first);
  dp->count = malloc(K * sizeof *dp->count);
  dp->ctrl = malloc(nc * sizeof *dp->ctrl);
  if (!dp->dt || !dp->first || !dp->count || !dp->ctrl)
    return hev_error_set(e, HEV_ENOMEM, "dp: out of memory");
  memcpy(dp->dt, p->dt_s, K * sizeof *dp->dt);
  memcpy(dp->first, p->first, K * sizeof *dp->first);
  memcpy(dp->count, p->count, K * sizeof *dp->count);
  memcpy(dp->ctrl, p->ctrl, nc * sizeof *dp->ctrl);
  return HEV_OK;
}

static int clampi(int i, int lo, int hi) { return i < lo ? lo : i > hi ? hi : i; }

/* Coarse-to-fine: solve p on o->coarse_points, and sweep dp's grid at step
 * k only within coarse_band coarse cells of that optimum's SOC at k. A
 * coarse grid with no sequence (the fine one may still have one) leaves
 * the whole grid to be swept. */
static int set_band(hev_dp *dp, const hev_dp_problem *p, const hev_dp_options *o, hev_err *e) {
  hev_dp_options oc = *o;
  oc.soc_points = o->coarse_points, oc.coarse_points = 0;
  hev_dp *c = NULL;
  hev_err ce;
  int rc = hev_dp_solve(p, &oc, &c, &ce);
  double *soc = c ? malloc(((size_t)dp->K + 1) * sizeof *soc) : NULL;
  if (rc == HEV_OK && soc && hev_dp_path(c, soc, NULL) < INF) {
    dp->band_lo = malloc((size_t)dp->K * sizeof *dp->band_lo);
    dp->band_hi = malloc((size_t)dp->K * sizeof *dp->band_hi);
    double w = o->coarse_band * c->h;
    for (int k = 0; dp->band_lo && dp->band_hi && k < dp->K; k++) {
      dp->band_lo[k] = clampi((int)ceil((soc[k] - w - dp->lo) * dp->inv_h), 0, dp->N - 1);
      dp->band_hi[k] = clampi((int)floor((soc[k] + w - dp->lo) * dp->inv_h), 0, dp->N - 1);
    }
    if (!dp->band_lo || !dp->band_hi) rc = hev_error_set(e, HEV_ENOMEM, "dp: out of memory for the band");
    dp->coarse = c, c = NULL; /* kept for fill_outside until the solve is done */
    dp->coarse_points = o->coarse_points;
  } else if (rc == HEV_ELIMIT || (rc == HEV_OK && soc)) {
    rc = HEV_OK;
  } else {
    rc = rc ? hev_error_set(e, rc, "%s", ce.msg) : hev_error_set(e, HEV_ENOMEM, "dp: out of memory");
  }
  free(soc);
  hev_dp_free(c);
  return rc;
}

int hev_dp_solve(const hev_dp_problem *p, const hev_dp_options *o, hev_dp **out, hev_err *e) {
  *out = NULL;
  hev_dp_options def = hev_dp_options_default();
  if (!o) o = &def;
  int rc = check_options(o, e);
  if (rc) return rc;
  const hev_dp_battery *b = &p->batt;
  if (p->steps < 1 || !(b->q_As > 0) || !(b->soc_min < b->soc_max) || !(b->eta > 0))
    return hev_error_set(e, HEV_EINVAL, "dp: needs steps >= 1, a capacity and a SOC window");
  double soc0 = isnan(o->soc_initial) ? 0.5 * (b->soc_min + b->soc_max) : o->soc_initial;
  double socf = isnan(o->soc_final_min) ? soc0 : o->soc_final_min;
  if (!(soc0 >= b->soc_min && soc0 <= b->soc_max && socf >= b->soc_min && socf <= b->soc_max))
    return hev_error_set(e, HEV_EINVAL, "dp: initial SOC %g and final SOC %g must be in the window %g..%g",
                         soc0, socf, b->soc_min, b->soc_max);
  hev_dp *dp = calloc(1, sizeof *dp);
  if (!dp) return hev_error_set(e, HEV_ENOMEM, "out of memory");
  dp->K = p->steps;
  dp->N = o->soc_points;
  dp->batt = *b;
  dp->lo = b->soc_min;
  dp->h = (b->soc_max - b->soc_min) / (dp->N - 1);
  dp->inv_h = 1.0 / dp->h;
  dp->x_top = dp->N - 1;
  dp->i_top = dp->N - 2;
  dp->soc0 = soc0;
  dp->soc_f = socf;
  dp->threads = 1;
#ifdef _OPENMP
  dp->threads = o->threads > 0 ? o->threads : omp_get_max_threads();
#endif
  dp->hook = (hev_control_hook){.choose = dp_choose, .ctx = dp};
  dp->progress = o->progress;
  dp->lanes = lanes_chosen();
  rc = copy_problem(dp, p, e);
  if (!rc) rc = alloc_grid(dp, e);
  if (!rc && o->coarse_points) rc = set_band(dp, p, o, e);
  if (rc) {
    hev_dp_free(dp);
    return rc;
  }
  for (int i = 0; i < dp->N; i++) er(b, dp->lo + i * dp->h, &dp->E[i], &dp->R[i]);
  dp->const_er = 1;
  for (int j = 1; j < HEV_DP_NT; j++)
    if (b->e_V[j] != b->e_V[0] || b->r_ohm[j] != b->r_ohm[0]) dp->const_er = 0;
  solve(dp);
  hev_dp_free(dp->coarse);
  dp->coarse = NULL;
  double *soc = malloc(((size_t)dp->K + 1) * sizeof *soc);
  dp->fuel_kg = soc ? hev_dp_path(dp, soc, NULL) : INF;
  if (soc && dp->fuel_kg == INF && dp->band_lo) { /* none inside the band: the whole grid */
    free(dp->band_lo), free(dp->band_hi);
    dp->band_lo = dp->band_hi = NULL;
    dp->coarse_points = 0;
    solve(dp);
    dp->fuel_kg = hev_dp_path(dp, soc, NULL);
  }
  dp->soc_final = soc ? soc[dp->K] : (double)NAN;
  free(soc);
  *out = dp;
  if (dp->fuel_kg == INF)
    return hev_error_set(e, HEV_ELIMIT, "dp: no control sequence ends at SOC >= %g from %g", socf, soc0);
  return HEV_OK;
}

/* ---- accessors ---- */

int hev_dp_steps(const hev_dp *dp) { return dp->K; }
int hev_dp_coarse_points(const hev_dp *dp) { return dp->coarse_points; }
int hev_dp_soc_points(const hev_dp *dp) { return dp->N; }
double hev_dp_soc_at(const hev_dp *dp, int i) { return dp->lo + i * dp->h; }
double hev_dp_fuel_kg(const hev_dp *dp) { return dp->fuel_kg; }
double hev_dp_soc_final(const hev_dp *dp) { return dp->soc_final; }
double hev_dp_cost_to_go(const hev_dp *dp, int k, int e, double soc) {
  return k < 0 || k > dp->K ? INF : interp(dp, k, e != 0, soc);
}
double hev_dp_boundary(const hev_dp *dp, int k, int e) {
  return k < 0 || k > dp->K ? (double)NAN : dp->bnd[k * 2 + (e != 0)];
}
int hev_dp_policy(const hev_dp *dp, int k, int e, int i) {
  if (k < 0 || k >= dp->K || i < 0 || i >= dp->N) return -1;
  return dp->pol[((size_t)k * 2 + (size_t)(e != 0)) * (size_t)dp->N + (size_t)i];
}
const hev_dp_ctrl *hev_dp_candidate(const hev_dp *dp, int k, int c) {
  if (k < 0 || k >= dp->K || c < 0 || c >= dp->count[k]) return NULL;
  return dp->ctrl + dp->first[k] + c;
}
