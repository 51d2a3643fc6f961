/* PMSM in d-q: steady-state operating points with id = 0 / MTPA and field
 * weakening, torque envelope, dynamic equations and a PI current controller. */
#include "hevsim/pmsm.h"

#include <math.h>
#include <stddef.h>

#include "hevsim/root.h"
#include "hevsim/units.h"

#define T hev_pmsm_params
#define REAL(k, f, sc, lo, hi, d, u, h)                                                    \
  {.key = k, .type = HEV_P_REAL, .offset = offsetof(T, f), .scale = sc, .min = lo,        \
   .max = hi, .def = d, .unit = u, .help = h}

static const char *const control_names[] = {"id0", "mtpa", NULL};
static const char *const loop_names[] = {"dynamic", "averaged", "analytic", NULL};

/* Defaults: seed 003, Table 2 (e-rickshaw PMSM: 3.77 kW, 300 V, 12 N m,
 * 6 poles, J 1.1e-3 kg m^2, flux 0.26603 V s, "line" resistance 1.93 Ohm and
 * inductance 11.4 mH, taken here as the per-phase Rs and Ld = Lq of a surface
 * machine, as in the Simulink PMSM block the paper uses). The current limit is
 * the current for the rated 12 N m at id = 0: 12 / (1.5 * 3 * 0.26603) A; the
 * speed limit, twice the rated speed 3.77 kW / 12 N m = 3000 rpm, is ours. */
static const hev_param params[] = {
    {.key = "pole_pairs", .type = HEV_P_INT, .offset = offsetof(T, pole_pairs), .scale = 1,
     .min = 1, .max = 100, .def = 3, .unit = "", .help = "pole pairs p (poles / 2)"},
    REAL("rs_ohm", rs_ohm, 1, 0.0, 1e3, 1.93, "Ohm", "stator phase resistance R"),
    REAL("ld_mH", ld_H, 1e-3, 1e-6, 1e4, 11.4, "mH", "d-axis inductance L_d"),
    REAL("lq_mH", lq_H, 1e-3, 1e-6, 1e4, 11.4, "mH", "q-axis inductance L_q"),
    REAL("psi_Vs", psi_Vs, 1, 1e-6, 100.0, 0.26603, "V*s", "permanent-magnet flux linkage"),
    REAL("inertia_kgm2", inertia_kgm2, 1, 1e-9, 1e3, 1.1e-3, "kg*m^2", "rotor inertia J"),
    REAL("current_max_A", current_max_A, 1, 1e-3, 1e5, 12.0 / (1.5 * 3 * 0.26603), "A",
         "peak phase current limit |i_dq|"),
    REAL("speed_max_rpm", speed_max_radps, HEV_RADPS_PER_RPM, 1.0, 1e6, 6000.0, "rpm",
         "highest shaft speed"),
    REAL("voltage_factor", voltage_factor, 1, 0.01, 1.0, 0.57735026918962576, "",
         "phase voltage peak limit per bus voltage (1/sqrt(3) for SVPWM)"),
    {.key = "control", .type = HEV_P_ENUM, .offset = offsetof(T, control), .def = 1,
     .names = control_names, .unit = "", .help = "control below base speed: id0 or mtpa"},
    {.key = "current_loop", .type = HEV_P_ENUM, .offset = offsetof(T, current_loop), .def = 0,
     .names = loop_names, .unit = "",
     .help = "forward mode: dynamic (d-q currents and PI integrators as ODE states), averaged "
             "(the PI loop's steady state within the voltage limit at every instant) or analytic "
             "(the dynamic loop in closed form in the output steps where the PI does not "
             "saturate, as dynamic where it does)"},
};
#undef T

const hev_schema hev_pmsm_schema = {"pmsm", params, sizeof params / sizeof params[0]};

hev_pmsm_params hev_pmsm_params_default(void) {
  hev_pmsm_params p;
  hev_schema_defaults(&hev_pmsm_schema, &p);
  return p;
}

static int bad(hev_err *e, const char *key, const char *what) {
  return hev_error_set(e, HEV_EINVAL, "pmsm.%s: %s", key, what);
}

static int pos(double x) { return x > 0 && isfinite(x); }

int hev_pmsm_params_check(const hev_pmsm_params *p, hev_err *e) {
  if (p->pole_pairs < 1) return bad(e, "pole_pairs", "must be >= 1");
  if (!(p->rs_ohm >= 0) || !isfinite(p->rs_ohm)) return bad(e, "rs_ohm", "must be >= 0");
  if (!pos(p->ld_H)) return bad(e, "ld_mH", "must be > 0");
  if (!pos(p->lq_H)) return bad(e, "lq_mH", "must be > 0");
  if (!pos(p->psi_Vs)) return bad(e, "psi_Vs", "must be > 0");
  if (!pos(p->inertia_kgm2)) return bad(e, "inertia_kgm2", "must be > 0");
  if (!pos(p->current_max_A)) return bad(e, "current_max_A", "must be > 0");
  if (!pos(p->speed_max_radps)) return bad(e, "speed_max_rpm", "must be > 0");
  if (!(p->voltage_factor > 0 && p->voltage_factor <= 1))
    return bad(e, "voltage_factor", "must be in (0, 1]");
  if (p->control != HEV_PMSM_ID0 && p->control != HEV_PMSM_MTPA)
    return bad(e, "control", "must be id0 or mtpa");
  if (p->current_loop != HEV_PMSM_LOOP_DYNAMIC && p->current_loop != HEV_PMSM_LOOP_AVERAGED &&
      p->current_loop != HEV_PMSM_LOOP_ANALYTIC)
    return bad(e, "current_loop", "must be dynamic, averaged or analytic");
  if (p->ld_H > p->lq_H && p->psi_Vs - (p->ld_H - p->lq_H) * p->current_max_A <= 0)
    return bad(e, "ld_mH", "L_d > L_q so far that the torque factor changes sign within I_max");
  return HEV_OK;
}

/* psi + (Ld - Lq) id: torque per q-axis current over 1.5 p. */
static double lam(const hev_pmsm_params *p, double id) {
  return p->psi_Vs + (p->ld_H - p->lq_H) * id;
}

double hev_pmsm_torque_Nm(const hev_pmsm_params *p, double id, double iq) {
  return 1.5 * p->pole_pairs * lam(p, id) * iq;
}

void hev_pmsm_voltage_ss(const hev_pmsm_params *p, double id, double iq, double wm, double *vd,
                         double *vq) {
  double we = p->pole_pairs * wm;
  *vd = p->rs_ohm * id - we * p->lq_H * iq;
  *vq = p->rs_ohm * iq + we * (p->ld_H * id + p->psi_Vs);
}

static double vmag(const hev_pmsm_params *p, double id, double iq, double wm) {
  double vd, vq;
  hev_pmsm_voltage_ss(p, id, iq, wm, &vd, &vq);
  return hypot(vd, vq);
}

/* The q current farthest in direction s with |v| = vmax at this id:
 * |v|^2 = a iq^2 + b iq + c0 is a quadratic in iq. 0 if no real root. */
static int iq_vlimit(const hev_pmsm_params *p, double id, double wm, double vmax, int s,
                     double *iq) {
  double r = p->rs_ohm, we = p->pole_pairs * wm, ld = p->ld_H * id + p->psi_Vs;
  double a = r * r + we * we * p->lq_H * p->lq_H, b = 2 * r * we * lam(p, id);
  double c = r * r * id * id + we * we * ld * ld - vmax * vmax, disc = b * b - 4 * a * c;
  if (disc < 0) return 0;
  *iq = (-b + s * sqrt(disc)) / (2 * a);
  return 1;
}

/* Torque magnitude reachable in direction s at this id, and its iq; -1 if none. */
static double t_dir(const hev_pmsm_params *p, double id, double wm, double vmax, int s,
                    double *iq) {
  double imax = p->current_max_A, iqv;
  if (lam(p, id) <= 0 || !iq_vlimit(p, id, wm, vmax, s, &iqv)) return -1;
  double amp = fmin(sqrt(fmax(imax * imax - id * id, 0.0)), s * iqv);
  if (amp < 0) return -1;
  *iq = s * amp;
  return 1.5 * p->pole_pairs * lam(p, id) * amp;
}

/* t_dir's current-limit bound at id: 1.5 p lam_max sqrt(imax^2 - id^2)
 * with lam_max the larger of lam at 0 and -imax (lam is linear in id), the
 * same expression as t_dir's, so t_dir(id) <= it; it does not rise with
 * |id|. The relative margin covers a compiler's different fused
 * multiply-adds in the two expressions (a few ulps). */
static double t_bound(const hev_pmsm_params *p, double lam_max, double id) {
  double imax = p->current_max_A;
  return 1.5 * p->pole_pairs * lam_max * sqrt(fmax(imax * imax - id * id, 0.0)) * (1 + 1e-13);
}

/* The largest discriminant of iq_vlimit's quadratic over id in [xa, xb]
 * (disc = b^2 - 4 a c is quadratic in id: an end or, concave, its vertex),
 * with slack for the rounding of its cancellation. */
static double disc_max(const hev_pmsm_params *p, double xa, double xb, double wm, double vmax) {
  double r = p->rs_ohm, we = p->pole_pairs * wm, e2 = we * we, dl = p->ld_H - p->lq_H;
  double a = r * r + e2 * p->lq_H * p->lq_H, x[3] = {xa, xb, xa}, dmax = -HUGE_VAL, mag = 0;
  double q2 = 4 * r * r * e2 * dl * dl - 4 * a * (r * r + e2 * p->ld_H * p->ld_H);
  double q1 = 8 * r * r * e2 * p->psi_Vs * dl - 8 * a * e2 * p->ld_H * p->psi_Vs;
  if (q2 < 0 && -q1 / (2 * q2) > xa && -q1 / (2 * q2) < xb) x[2] = -q1 / (2 * q2);
  for (int i = 0; i < 3; i++) {
    double b = 2 * r * we * lam(p, x[i]), ld = p->ld_H * x[i] + p->psi_Vs;
    double c = r * r * x[i] * x[i] + e2 * ld * ld;
    dmax = fmax(dmax, b * b - 4 * a * (c - vmax * vmax));
    mag = fmax(mag, b * b + 4 * a * (c + vmax * vmax));
  }
  return dmax + 1e-10 * mag;
}

/* An upper bound of t_dir over id in [xa, xb] (xa <= xb <= 0): lam and
 * -s b (b = 2 R w_e lam) are linear in id, so largest at an end, the
 * current limit's amplitude is largest at xb, the discriminant's bound is
 * disc_max's; a relative margin on the product. -1 when no point of the
 * interval has a torque (NAN for NAN inputs: then nothing is shown). */
static double t_dir_bound(const hev_pmsm_params *p, double xa, double xb, double wm, double vmax,
                          int s) {
  double r = p->rs_ohm, we = p->pole_pairs * wm, imax = p->current_max_A;
  double la = lam(p, xa), lb = lam(p, xb), lhi = fmax(la, lb), dmax;
  if (!(lhi > 0)) return lhi <= 0 ? -1 : (double)NAN;
  if (!((dmax = disc_max(p, xa, xb, wm, vmax)) >= 0)) return dmax < 0 ? -1 : (double)NAN;
  double a = r * r + we * we * p->lq_H * p->lq_H;
  double mb = fmax(-s * 2 * r * we * la, -s * 2 * r * we * lb);
  double amp = fmin(sqrt(fmax(imax * imax - xb * xb, 0.0)), (mb + sqrt(dmax)) / (2 * a));
  return 1.5 * p->pole_pairs * lhi * fabs(amp) * (1 + 1e-10);
}

/* Whether every scan point k of [ka, kb] of n has t_dir below t (strict),
 * or not above it (!strict: a NaN is not above, as the scan's test takes
 * it), bisecting the interval while its bound does not show it. */
static int below(const hev_pmsm_params *p, double wm, double vmax, int s, int ka, int kb, int n,
                 double t, int strict) {
  double imax = p->current_max_A, q;
  if (ka > kb || t_dir_bound(p, -imax * kb / n, -imax * ka / n, wm, vmax, s) < t) return 1;
  if (kb - ka < 4) {
    for (int k = ka; k <= kb; k++) {
      double tk = t_dir(p, -imax * k / n, wm, vmax, s, &q);
      if (strict ? !(tk < t) : tk > t) return 0;
    }
    return 1;
  }
  int km = ka + (kb - ka) / 2;
  return below(p, wm, vmax, s, ka, km, n, t, strict) &&
         below(p, wm, vmax, s, km + 1, kb, n, t, strict);
}

/* A candidate for the scan's best point: a ternary search of t_dir over
 * the scan's points (the torque is unimodal in id where it is feasible,
 * and the infeasible points, -1, lie nearest id = 0, at speed, for the
 * machines here; scan_best verifies, it does not rely on it). */
static int candidate(const hev_pmsm_params *p, double wm, double vmax, int s, int n) {
  double imax = p->current_max_A, q;
  int lo = 0, hi = n;
  while (hi - lo > 2) {
    int m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    double t1 = t_dir(p, -imax * m1 / n, wm, vmax, s, &q);
    if (t1 < t_dir(p, -imax * m2 / n, wm, vmax, s, &q) || t1 < 0) /* none near id = 0 at speed */
      lo = m1 + 1;
    else hi = m2;
  }
  int m = lo;
  double tm = t_dir(p, -imax * lo / n, wm, vmax, s, &q);
  for (int k = lo + 1; k <= hi; k++) {
    double t = t_dir(p, -imax * k / n, wm, vmax, s, &q);
    if (t > tm) tm = t, m = k;
  }
  return m;
}

/* envelope's scan result without the scan (1, *kb, *best) when it can be
 * shown: for the candidate m with torque t_m > 0, let K be the first point
 * whose current-limit bound t_bound is at most t_m (t_bound does not rise
 * with k, so bisection finds it). With K >= m, every point before m below
 * t_m and none in (m, K) above it, the scan reaches m without stopping
 * (the bounds before m exceed t_m, the best so far is below it), takes m
 * (strict >), keeps it to K and stops there: its best point is m. 0 when
 * not shown (the scan runs). */
static int scan_best(const hev_pmsm_params *p, double wm, double vmax, int s, double lam_max,
                     int n, int *kb, double *best) {
  double imax = p->current_max_A, q;
  int m = candidate(p, wm, vmax, s, n);
  double tm = t_dir(p, -imax * m / n, wm, vmax, s, &q);
  if (!(tm > 0)) return 0;
  int lo = -1, hi = n + 1; /* t_bound(x_lo) > tm, t_bound(x_hi) <= tm */
  while (hi - lo > 1) {
    int mid = lo + (hi - lo) / 2;
    if (t_bound(p, lam_max, -imax * mid / n) <= tm) hi = mid;
    else lo = mid;
  }
  if (hi < m || !below(p, wm, vmax, s, 0, m - 1, n, tm, 1) ||
      !below(p, wm, vmax, s, m + 1, hi - 1 < n ? hi - 1 : n, n, tm, 0))
    return 0;
  *kb = m;
  *best = tm;
  return 1;
}

/* The golden-section refine of t_dir around the scan's best point kb of
 * n: the torque, its currents in *id, *iq. */
static double refine(const hev_pmsm_params *p, double wm, double vmax, int s, int kb, int n,
                     double *id, double *iq) {
  double imax = p->current_max_A, q;
  double lo = -imax * fmin(kb + 1, n) / n, hi = -imax * fmax(kb - 1, 0) / n;
  const double g = 0.61803398874989485;
  for (int k = 0; k < 120 && hi - lo > 1e-13 * imax; k++) {
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    if (t_dir(p, x1, wm, vmax, s, &q) >= t_dir(p, x2, wm, vmax, s, &q)) hi = x2;
    else lo = x1;
  }
  double xm = 0.5 * (lo + hi), tm = t_dir(p, xm, wm, vmax, s, &q);
  double x0 = -imax * kb / n, q0, t0 = t_dir(p, x0, wm, vmax, s, &q0);
  if (t0 >= tm) xm = x0, tm = t0, q = q0; /* the scan point may be an end */
  *id = xm;
  *iq = q;
  return tm;
}

/* Scan then golden-section refine of t_dir over id in [-imax, 0]. The scan
 * is replaced by scan_best's result where that can be shown (after its
 * first two points: at id = 0 on the current limit it ends there). The scan
 * ends where the bound of every later point (|id| only grows) is at most
 * the best torque so far: no later point can beat it (the strict >), so
 * the scan's best point is the full scan's. When that point is id = 0 on
 * the current limit (t_dir's value there is exactly the bound's product)
 * with lam largest there, no point of the refine's bracket [-imax / N, 0]
 * can beat it and the end point is taken, as the refine's last comparison
 * would: the same currents and torque bit for bit. */
static double envelope(const hev_pmsm_params *p, double wm, double vmax, int s, double *id,
                       double *iq) {
  enum { N = 400 };
  double imax = p->current_max_A, best = -1, q;
  double l0 = lam(p, 0.0), lmax = fmax(l0, lam(p, -imax));
  int kb = 0;
  for (int k = 0; k <= N; k++) {
    if (k == 2 && scan_best(p, wm, vmax, s, lmax, N, &kb, &best)) break;
    double x = -imax * k / N, t = t_dir(p, x, wm, vmax, s, &q);
    if (t > best) best = t, kb = k;
    if (t_bound(p, lmax, x) <= best) break;
  }
  if (best < 0) return -1;
  if (kb == 0 && l0 >= lmax && best == 1.5 * p->pole_pairs * l0 * sqrt(imax * imax)) {
    *id = -imax * 0 / N; /* -0.0, as the scan's point */
    t_dir(p, *id, wm, vmax, s, iq);
    return best;
  }
  return refine(p, wm, vmax, s, kb, N, id, iq);
}

double hev_pmsm_torque_max_Nm(const hev_pmsm_params *p, double wm, double vdc, int sign,
                              double *id, double *iq) {
  hev_pmsm_env env;
  hev_pmsm_envelope(p, wm, vdc, sign, &env);
  return hev_pmsm_env_torque_Nm(&env, id, iq);
}

double hev_pmsm_env_torque_Nm(const hev_pmsm_env *env, double *id, double *iq) {
  double d = env->id_A, q = env->iq_A, t = env->torque_Nm;
  int sign = env->sign;
  if (t < 0) t = d = q = 0;
  if (id) *id = d;
  if (iq) *iq = q;
  return sign < 0 ? -t : t;
}

double hev_pmsm_mtpa_id_A(const hev_pmsm_params *p, double i) {
  double dl = p->lq_H - p->ld_H;
  if (dl == 0) return 0.0;
  return (p->psi_Vs - sqrt(p->psi_Vs * p->psi_Vs + 8 * dl * dl * i * i)) / (4 * dl);
}

/* MTPA torque at current i above the wanted torque (>= 0: reaches it). */
struct mtpa_gap {
  const hev_pmsm_params *p;
  double t_Nm;
};

static double mtpa_gap_fn(double i, void *q) {
  const struct mtpa_gap *g = q;
  double d = hev_pmsm_mtpa_id_A(g->p, i);
  return 1.5 * g->p->pole_pairs * lam(g->p, d) * sqrt(fmax(i * i - d * d, 0.0)) - g->t_Nm;
}

/* Control-law currents for torque t (signed). */
static void law_point(const hev_pmsm_params *p, double t, double *id, double *iq) {
  double k = 1.5 * p->pole_pairs;
  *id = 0;
  *iq = t / (k * p->psi_Vs);
  if (p->control != HEV_PMSM_MTPA || p->ld_H == p->lq_H || t == 0) return;
  /* The MTPA current for |t|: at most the id = 0 current |iq| (MTPA's
   * torque per ampere is the highest), the bracket's upper end reaches |t|. */
  struct mtpa_gap g = {p, fabs(t)};
  double i, hi = fabs(*iq);
  hev_root_brent(mtpa_gap_fn, &g, 0.0, hi, 1e-14, &i, NULL, &hi);
  if (!(mtpa_gap_fn(hi, &g) >= 0)) hi = fabs(*iq);
  *id = hev_pmsm_mtpa_id_A(p, hi);
  *iq = t / (k * lam(p, *id));
}

/* Constraint excess on the constant-torque curve at this id (<= 0: feasible). */
static double excess(const hev_pmsm_params *p, double t, double id, double wm, double vmax,
                     double *iq) {
  *iq = t / (1.5 * p->pole_pairs * lam(p, id));
  double i = hypot(id, *iq);
  return fmax(vmag(p, id, *iq, wm) / vmax, i / p->current_max_A) - 1;
}

/* Whether hypot(a, b) / lim > 1 (quot) or hypot(a, b) > lim,
 * decided from a^2 + b^2 against lim^2 (lim > 0) when they differ by more than
 * round-off (1e-12 relative, far above the few ulps of either side), else
 * by that test itself: the same answer, without the hypot almost always. */
static int over(double a, double b, double lim, int quot) {
  double s2 = a * a + b * b, l2 = lim * lim;
  if (lim > 0 && s2 > l2 * (1 + 1e-12)) return 1;
  if (lim > 0 && s2 < l2 * (1 - 1e-12)) return 0;
  return quot ? hypot(a, b) / lim > 1 : hypot(a, b) > lim;
}

/* excess(...) > 0, decided by over() on each limit (fmax(x, y) - 1 > 0 is
 * x > 1 or y > 1). */
static int excess_pos(const hev_pmsm_params *p, double t, double id, double wm, double vmax) {
  double iq = t / (1.5 * p->pole_pairs * lam(p, id)), vd, vq;
  if (over(id, iq, p->current_max_A, 1)) return 1;
  hev_pmsm_voltage_ss(p, id, iq, wm, &vd, &vq);
  return over(vd, vq, vmax, 1);
}

struct excess_at {
  const hev_pmsm_params *p;
  double t_Nm, wm_radps, vmax_V;
};

static double excess_fn(double id, void *q) {
  const struct excess_at *c = q;
  double iq;
  return excess(c->p, c->t_Nm, id, c->wm_radps, c->vmax_V, &iq);
}

/* weaken's scan point k of n from id0. */
static double weak_x(const hev_pmsm_params *p, double id0, int k, int n) {
  return id0 + (-p->current_max_A - id0) * k / n;
}

/* |v|^2 (steady state) at id on a surface machine's constant-torque curve
 * (iq as excess_pos forms it) less its rounding slack: at most what
 * excess_pos's voltage test computes there. */
static double v2_low(const hev_pmsm_params *p, double t, double id, double wm) {
  double iq = t / (1.5 * p->pole_pairs * lam(p, id)), we = p->pole_pairs * wm, vd, vq;
  hev_pmsm_voltage_ss(p, id, iq, wm, &vd, &vq);
  double r = p->rs_ohm, a = r * id, b = we * p->lq_H * iq, c = r * iq, d = we * p->ld_H * id;
  double e = we * p->psi_Vs;
  return vd * vd + vq * vq - 1e-10 * (a * a + b * b + c * c + d * d + e * e);
}

/* Whether every scan point k of [ka, kb] (of n from id0) fails
 * excess_pos's voltage or current test, by bounds or, where they do not
 * show it, by excess_pos itself. A surface machine: iq is the same at
 * every id, |v|^2 is a convex quadratic in id, least at its vertex or an
 * end, and |i|^2 is least at the end nearest id = 0 (xa, as id0 <= 0). */
static int all_over(const hev_pmsm_params *p, double t, double id0, double wm, double vmax,
                    int ka, int kb, int n) {
  double xa = weak_x(p, id0, ka, n), xb = weak_x(p, id0, kb, n), we = p->pole_pairs * wm;
  double xv = -(we * we * p->ld_H * p->psi_Vs) / (p->rs_ohm * p->rs_ohm + we * we * p->ld_H * p->ld_H);
  double lo = xv < xb ? v2_low(p, t, xb, wm) : xv > xa ? v2_low(p, t, xa, wm) : v2_low(p, t, xv, wm);
  double iq = t / (1.5 * p->pole_pairs * p->psi_Vs), imax = p->current_max_A;
  if (lo > vmax * vmax * (1 + 1e-9)) return 1;
  if (xa <= 0 && xa * xa + iq * iq > imax * imax * (1 + 1e-9)) return 1;
  if (kb - ka < 4) {
    for (int k = ka; k <= kb; k++)
      if (!excess_pos(p, t, weak_x(p, id0, k, n), wm, vmax)) return 0;
    return 1;
  }
  int km = ka + (kb - ka) / 2;
  return all_over(p, t, id0, wm, vmax, ka, km, n) && all_over(p, t, id0, wm, vmax, km + 1, kb, n);
}

/* weak_first's candidate: the first feasible point near the voltage
 * limit's upper root, 0 when there is none near it. */
static int weak_candidate(const hev_pmsm_params *p, double t, double id0, double wm, double vmax,
                          int n) {
  double r = p->rs_ohm, we = p->pole_pairs * wm, iq = t / (1.5 * p->pole_pairs * p->psi_Vs);
  double a = r * r + we * we * p->ld_H * p->ld_H, b = 2 * we * we * p->ld_H * p->psi_Vs;
  double c = we * we * p->lq_H * p->lq_H * iq * iq + (r * iq + we * p->psi_Vs) * (r * iq + we * p->psi_Vs);
  double disc = b * b - 4 * a * (c - vmax * vmax);
  if (!(disc >= 0)) return 0;
  double xh = (-b + sqrt(disc)) / (2 * a), kc = (id0 - xh) * n / (id0 + p->current_max_A);
  if (!(kc > -1 && kc < n + 1)) return 0;
  int k = kc < 1 ? 1 : kc > n ? n : (int)ceil(kc), steps = 0;
  while (k <= n && excess_pos(p, t, weak_x(p, id0, k, n), wm, vmax) && steps++ < 3) k++;
  while (k > 1 && !excess_pos(p, t, weak_x(p, id0, k - 1, n), wm, vmax) && steps++ < 6) k--;
  return k > n || excess_pos(p, t, weak_x(p, id0, k, n), wm, vmax) ? 0 : k;
}

/* weaken's first feasible scan point without the scan, on a surface
 * machine (L_d = L_q: lam = psi > 0 at every point, so the scan's lam test
 * never ends it): the candidate where the voltage limit's upper root in id
 * falls, moved to the first feasible point near it, shown first by
 * all_over on every point before it; n + 1 when all_over shows that no
 * point is feasible. 0 when neither is shown (the scan runs). */
static int weak_first(const hev_pmsm_params *p, double t, double id0, double wm, double vmax,
                      int n) {
  if (p->ld_H != p->lq_H || !(id0 <= 0)) return 0;
  int k = weak_candidate(p, t, id0, wm, vmax, n);
  if (k) return k == 1 || all_over(p, t, id0, wm, vmax, 1, k - 1, n) ? k : 0;
  return all_over(p, t, id0, wm, vmax, 1, n, n) ? n + 1 : 0;
}

/* Field weakening: the first feasible id below the law point on the
 * constant-torque curve, by scan (or weak_first where it shows the scan's
 * point) and Brent's method (hev_root_brent). 0 if none. */
static int weaken(const hev_pmsm_params *p, double t, double id0, double wm, double vmax,
                  double *id, double *iq) {
  enum { N = 400 };
  double imax = p->current_max_A, prev = id0, q;
  int k0 = weak_first(p, t, id0, wm, vmax, N);
  if (k0 > N) return 0;
  if (k0 > 1) prev = weak_x(p, id0, k0 - 1, N);
  for (int k = k0 ? k0 : 1; k <= N; k++) {
    double x = id0 + (-imax - id0) * k / N;
    if (lam(p, x) <= 0) return 0;
    if (excess_pos(p, t, x, wm, vmax)) {
      prev = x;
      continue;
    }
    struct excess_at c = {p, t, wm, vmax};
    double r, lo = x; /* x feasible, prev not: the bracket's lower end stays feasible */
    hev_root_brent(excess_fn, &c, x, prev, 1e-14, &r, &lo, NULL);
    if (!(excess(p, t, lo, wm, vmax, &q) <= 0)) lo = x;
    *id = lo;
    excess(p, t, lo, wm, vmax, iq);
    return 1;
  }
  return 0;
}

static void fill_op(const hev_pmsm_params *p, double treq, double wm, double vmax, double id,
                    double iq, hev_pmsm_op *o) {
  o->torque_req_Nm = treq;
  o->w_m_radps = wm;
  o->w_e_radps = p->pole_pairs * wm;
  o->id_A = id;
  o->iq_A = iq;
  o->i_A = hypot(id, iq);
  hev_pmsm_voltage_ss(p, id, iq, wm, &o->vd_V, &o->vq_V);
  o->v_V = hypot(o->vd_V, o->vq_V);
  o->v_max_V = vmax;
  o->torque_Nm = hev_pmsm_torque_Nm(p, id, iq);
  o->p_elec_W = 1.5 * (o->vd_V * id + o->vq_V * iq);
  o->p_mech_W = o->torque_Nm * wm;
  o->p_cu_W = 1.5 * p->rs_ohm * o->i_A * o->i_A;
  o->field_weakening = 0;
  o->limited = 0;
  if (o->i_A >= p->current_max_A * (1 - 1e-9)) o->limited |= HEV_PMSM_LIM_CURRENT;
  if (o->v_V >= vmax * (1 - 1e-9)) o->limited |= HEV_PMSM_LIM_VOLTAGE;
}

static int finish(const hev_pmsm_params *p, hev_pmsm_op *o, hev_err *e) {
  if (fabs(o->w_m_radps) > p->speed_max_radps) o->limited |= HEV_PMSM_LIM_SPEED;
  if (!(o->limited & (HEV_PMSM_LIM_TORQUE | HEV_PMSM_LIM_SPEED))) return HEV_OK;
  return hev_error_set(e, HEV_ELIMIT,
                       "pmsm: torque %g N m at %g rad/s: reached %g N m (flags %d)",
                       o->torque_req_Nm, o->w_m_radps, o->torque_Nm, o->limited);
}

void hev_pmsm_envelope(const hev_pmsm_params *p, double wm, double vdc, int sign,
                       hev_pmsm_env *env) {
  env->w_m_radps = wm;
  env->v_dc_V = vdc;
  env->sign = sign < 0 ? -1 : 1;
  env->torque_Nm = envelope(p, wm, p->voltage_factor * vdc, env->sign, &env->id_A, &env->iq_A);
}

int hev_pmsm_operate(const hev_pmsm_params *p, double t, double wm, double vdc, hev_pmsm_op *o,
                     hev_err *e) {
  if (!isfinite(t) || !isfinite(wm) || !pos(vdc))
    return hev_error_set(e, HEV_EINVAL, "pmsm: bad request (T %g N m, w %g rad/s, V_dc %g V)",
                         t, wm, vdc);
  hev_pmsm_env env;
  hev_pmsm_envelope(p, wm, vdc, t < 0 ? -1 : 1, &env);
  return hev_pmsm_operate_env(p, t, &env, o, e);
}

int hev_pmsm_operate_env(const hev_pmsm_params *p, double t, const hev_pmsm_env *env,
                         hev_pmsm_op *o, hev_err *e) {
  double wm = env->w_m_radps, vdc = env->v_dc_V;
  if (!isfinite(t) || !isfinite(wm) || !pos(vdc) || env->sign != (t < 0 ? -1 : 1))
    return hev_error_set(e, HEV_EINVAL,
                         "pmsm: bad request (T %g N m, w %g rad/s, V_dc %g V, envelope sign %d)",
                         t, wm, vdc, env->sign);
  double vmax = p->voltage_factor * vdc, id = env->id_A, iq = env->iq_A;
  double tenv = env->torque_Nm;
  if (tenv < 0) {
    fill_op(p, t, wm, vmax, 0, 0, o);
    return hev_error_set(e, HEV_EINFEASIBLE,
                         "pmsm: at %g rad/s no current keeps |v| within %g V", wm, vmax);
  }
  if (fabs(t) > tenv) {
    fill_op(p, t, wm, vmax, id, iq, o);
    o->limited |= HEV_PMSM_LIM_TORQUE;
    o->field_weakening = id < 0 && (o->limited & HEV_PMSM_LIM_VOLTAGE);
    return finish(p, o, e);
  }
  double lid, liq;
  law_point(p, t, &lid, &liq);
  if (excess_pos(p, t, lid, wm, vmax)) {
    int ok = weaken(p, t, lid, wm, vmax, &lid, &liq);
    if (!ok) lid = id, liq = iq; /* only the envelope point is left */
    fill_op(p, t, wm, vmax, lid, liq, o);
    o->field_weakening = 1;
    if (!ok) o->limited |= HEV_PMSM_LIM_TORQUE;
    return finish(p, o, e);
  }
  fill_op(p, t, wm, vmax, lid, liq, o);
  return finish(p, o, e);
}

/* The low-speed maximum-torque point (at I_max) meets |v| = vmax at w_e:
 * |v|^2 = a w_e^2 + b w_e + c. */
double hev_pmsm_base_speed_radps(const hev_pmsm_params *p, double vdc) {
  double imax = p->current_max_A, vmax = p->voltage_factor * vdc, r = p->rs_ohm;
  double id = p->control == HEV_PMSM_MTPA ? hev_pmsm_mtpa_id_A(p, imax) : 0.0;
  double iq = sqrt(imax * imax - id * id), ld = p->ld_H * id + p->psi_Vs;
  double a = p->lq_H * iq * p->lq_H * iq + ld * ld, b = 2 * r * iq * lam(p, id);
  double c = r * r * imax * imax - vmax * vmax, disc = b * b - 4 * a * c;
  if (c >= 0 || disc < 0) return 0.0;
  return (-b + sqrt(disc)) / (2 * a) / p->pole_pairs;
}

double hev_pmsm_deriv(const hev_pmsm_params *p, double id, double iq, double vd, double vq,
                      double wm, double *did, double *diq) {
  double we = p->pole_pairs * wm;
  *did = (vd - p->rs_ohm * id + we * p->lq_H * iq) / p->ld_H;
  *diq = (vq - p->rs_ohm * iq - we * (p->ld_H * id + p->psi_Vs)) / p->lq_H;
  return hev_pmsm_torque_Nm(p, id, iq);
}

double hev_pmsm_accel_radps2(const hev_pmsm_params *p, double te, double load) {
  return (te - load) / p->inertia_kgm2;
}

void hev_pmsm_pi_init(hev_pmsm_pi *c, const hev_pmsm_params *p, double wc) {
  c->kp_d = p->ld_H * wc;
  c->kp_q = p->lq_H * wc;
  c->ki_d = c->ki_q = p->rs_ohm * wc;
  c->xd_V = c->xq_V = 0;
}

int hev_pmsm_pi_output(const hev_pmsm_pi *c, const hev_pmsm_params *p, double idr, double iqr,
                       double id, double iq, double wm, double vmax, double *vd, double *vq,
                       double *dxd, double *dxq) {
  double we = p->pole_pairs * wm, ed = idr - id, eq = iqr - iq;
  double ud = c->kp_d * ed + c->xd_V - we * p->lq_H * iq;
  double uq = c->kp_q * eq + c->xq_V + we * (p->ld_H * id + p->psi_Vs);
  int sat = over(ud, uq, vmax, 0); /* hypot(ud, uq) > vmax: the hypot only when saturated */
  double k = sat ? vmax / hypot(ud, uq) : 1.0;
  *vd = k * ud;
  *vq = k * uq;
  *dxd = c->ki_d * ed;
  *dxq = c->ki_q * eq;
  if (sat && ed * ud > 0) *dxd = 0; /* clamp: this error only deepens saturation */
  if (sat && eq * uq > 0) *dxq = 0;
  return sat;
}

int hev_pmsm_pi_update(hev_pmsm_pi *c, const hev_pmsm_params *p, double idr, double iqr,
                       double id, double iq, double wm, double vmax, double dt, double *vd,
                       double *vq) {
  double dxd, dxq;
  int sat = hev_pmsm_pi_output(c, p, idr, iqr, id, iq, wm, vmax, vd, vq, &dxd, &dxq);
  c->xd_V += dxd * dt;
  c->xq_V += dxq * dt;
  return sat;
}

/* The averaged current loop: the PI's steady state (di/dt = 0, integrators
 * settled) for held references at a speed. Within the voltage limit the
 * integral action removes the error: i = i_ref. Beyond it the d axis keeps
 * its reference and i_q is the largest of its sign the voltage allows there
 * (|v_ss(id_ref, iq)| = v_max); with no such i_q (the d reference alone
 * exceeds the limit), i_q = 0 and i_d the limit's point on the d axis
 * nearest the reference, or 0 when none. */
int hev_pmsm_current_ss(const hev_pmsm_params *p, double idr, double iqr, double wm, double vmax,
                        double *id, double *iq) {
  *id = idr;
  *iq = iqr;
  if (vmag(p, idr, iqr, wm) <= vmax) return 0;
  int s = iqr < 0 ? -1 : 1;
  double q;
  if (iq_vlimit(p, idr, wm, vmax, s, &q) && s * q >= 0) {
    *iq = q;
    return 1;
  }
  *iq = 0;
  /* |v|^2 at iq = 0: (R id)^2 + (w_e (L_d id + psi))^2, a quadratic in id */
  double r = p->rs_ohm, we = p->pole_pairs * wm, a = r * r + we * we * p->ld_H * p->ld_H;
  double b = 2 * we * we * p->ld_H * p->psi_Vs, c = we * we * p->psi_Vs * p->psi_Vs - vmax * vmax;
  double disc = b * b - 4 * a * c;
  if (disc < 0) return *id = 0.0, 1;
  double lo = (-b - sqrt(disc)) / (2 * a), hi = (-b + sqrt(disc)) / (2 * a);
  *id = fabs(lo - idr) < fabs(hi - idr) ? lo : hi;
  return 1;
}
