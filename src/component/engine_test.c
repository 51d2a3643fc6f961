/* Engine: fuel against BSFC by hand, idle, cut-off, clipping, friction,
 * Willans line, default maps, optimal line against a brute-force scan. */
#include "core/testutil.h"
#include "component/component_views.h"
#include "hevsim/engine.h"
#include "hevsim/units.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <string.h>

#define RPM HEV_RADPS_PER_RPM

static void base_params(hev_engine_params *p) {
  hev_engine_params_default(p);
  p->power_W = 73.6e3;
  p->speed_max_radps = 6230 * RPM;
  p->speed_idle_radps = 830 * RPM;
}

static hev_engine *make(const hev_engine_params *p) {
  hev_engine *g = NULL;
  hev_err e;
  if (hev_engine_new(p, &g, &e) != HEV_OK) fail_msg("hev_engine_new: %s", e.msg);
  return g;
}

static void check_balance(const hev_engine_op *op) {
  HEV_CHECK_ABS(op->fuel_W, op->mech_W + op->loss_W, 1e-9 * (1 + fabs(op->fuel_W)));
  assert_true(op->loss_W >= 0);
}

/* A constant-BSFC map: fuel = bsfc T w / 3.6e9 is bilinear, so exact. */
static void bsfc_map(hev_engine_params *p, double bsfc) {
  hev_map2 *m = &p->fuel_map;
  m->nx = 7;
  m->ny = 6;
  for (int i = 0; i < m->nx; i++) m->x[i] = (800.0 + 950.0 * i) * RPM;
  for (int j = 0; j < m->ny; j++) m->y[j] = 12.5 + 30.0 * j;
  for (int k = 0; k < m->nx * m->ny; k++) m->z[k] = bsfc;
  p->fuel_map_kind = HEV_ENGINE_MAP_BSFC;
}

static void test_bsfc_hand(void **state) {
  (void)state;
  static hev_engine_params p;
  base_params(&p);
  bsfc_map(&p, 247.3);
  p.idle_fuel_kgps = 0.2137e-3;
  hev_engine *g = make(&p);
  double w = 2871 * RPM, t = 93.7;
  hev_engine_op op;
  HEV_CHECK_RC(hev_engine_eval(g, w, t, &op), HEV_OK);
  HEV_CHECK_REL(op.fuel_kgps, 247.3 * t * w / 3.6e9, 1e-12);
  HEV_CHECK_REL(op.fuel_W, op.fuel_kgps * 43.4e6, 1e-12);
  check_balance(&op);
  /* Idle, no load: the idle fuel rate. */
  HEV_CHECK_RC(hev_engine_eval(g, 830 * RPM, 0.0, &op), HEV_OK);
  HEV_CHECK_REL(op.fuel_kgps, 0.2137e-3, 1e-12);
  assert_int_equal(op.fuel_cut, 0);
  check_balance(&op);
  /* Full load clipped and flagged. */
  double tmax = hev_engine_torque_max_Nm(g, w);
  HEV_CHECK_RC(hev_engine_eval(g, w, tmax + 17.3, &op), HEV_ELIMIT);
  assert_int_equal(op.clipped, 1);
  HEV_CHECK_REL(op.torque_Nm, tmax, 0);
  check_balance(&op);
  /* Speed beyond max: clamped and flagged. */
  HEV_CHECK_RC(hev_engine_eval(g, 7000 * RPM, 20.0, &op), HEV_ELIMIT);
  HEV_CHECK_REL(op.omega_radps, 6230 * RPM, 1e-15);
  /* Off. */
  HEV_CHECK_RC(hev_engine_eval(g, 0, 0, &op), HEV_OK);
  HEV_CHECK_REL(op.fuel_kgps, 0, 0);
  hev_engine_free(g);
}

static void test_rate_map_and_cutoff(void **state) {
  (void)state;
  static hev_engine_params p;
  base_params(&p);
  hev_map2 *m = &p.fuel_map;
  m->nx = 5;
  m->ny = 4;
  for (int i = 0; i < m->nx; i++) m->x[i] = (700.0 + 1500.0 * i) * RPM;
  for (int j = 0; j < m->ny; j++) m->y[j] = 55.0 * j;
  /* rate g/s = 0.11 + 2.3e-4 w + 0.0187 T (w rad/s): bilinear, so exact. */
  for (int i = 0; i < m->nx; i++)
    for (int j = 0; j < m->ny; j++) m->z[i * m->ny + j] = 0.11 + 2.3e-4 * m->x[i] + 0.0187 * m->y[j];
  p.fuel_map_kind = HEV_ENGINE_MAP_RATE;
  p.displacement_m3 = 1.987e-3;
  p.fuel_cut_speed_radps = 1300 * RPM;
  hev_engine *g = make(&p);
  double w = 3413 * RPM, t = 61.9;
  hev_engine_op op;
  HEV_CHECK_RC(hev_engine_eval(g, w, t, &op), HEV_OK);
  HEV_CHECK_REL(op.fuel_kgps, (0.11 + 2.3e-4 * w + 0.0187 * t) * 1e-3, 1e-12);
  /* Idle default: the map at zero torque. */
  HEV_CHECK_RC(hev_engine_eval(g, 830 * RPM, 0.0, &op), HEV_OK);
  HEV_CHECK_REL(op.fuel_kgps, (0.11 + 2.3e-4 * 830 * RPM) * 1e-3, 1e-12);
  /* Overrun above the cut-off speed asking for all the drag or more: no
     fuel, drags with friction (the rest is for the brakes, not a clip). */
  double tf = hev_engine_torque_friction_Nm(g, w);
  assert_true(tf > 0);
  HEV_CHECK_RC(hev_engine_eval(g, w, -1.7 * tf, &op), HEV_OK);
  assert_int_equal(op.fuel_cut, 1);
  HEV_CHECK_REL(op.fuel_kgps, 0, 0);
  HEV_CHECK_REL(op.torque_Nm, -tf, 0);
  check_balance(&op);
  /* A lighter overrun load is met exactly on the Willans line (throttled). */
  HEV_CHECK_RC(hev_engine_eval(g, w, -0.41 * tf, &op), HEV_OK);
  assert_int_equal(op.fuel_cut, 0);
  HEV_CHECK_REL(op.torque_Nm, -0.41 * tf, 1e-15);
  HEV_CHECK_REL(op.fuel_kgps, (0.11 + 2.3e-4 * w) * 1e-3 * 0.59, 1e-12);
  check_balance(&op);
  /* Below the cut-off speed: the Willans line from no-load fuel to 0 at
     -T_f, but never below the idle rate (830 rpm, no load:
     0.11 + 2.3e-4 x 86.917 = 0.12999 g/s): at 1100 rpm, -0.37 T_f the line
     gives 0.63 x (0.11 + 2.3e-4 x 115.19) = 0.08599 g/s, so the idle rate. */
  double wl = 1100 * RPM, tfl = hev_engine_torque_friction_Nm(g, wl);
  double idle_kgps = (0.11 + 2.3e-4 * 830 * RPM) * 1e-3;
  HEV_CHECK_RC(hev_engine_eval(g, wl, -0.37 * tfl, &op), HEV_OK);
  assert_int_equal(op.fuel_cut, 0);
  assert_true((0.11 + 2.3e-4 * wl) * 1e-3 * 0.63 < idle_kgps);
  HEV_CHECK_REL(op.fuel_kgps, idle_kgps, 1e-12);
  check_balance(&op);
  HEV_CHECK_RC(hev_engine_eval(g, wl, -2 * tfl, &op), HEV_ELIMIT);
  HEV_CHECK_REL(op.torque_Nm, -tfl, 0);
  HEV_CHECK_REL(op.fuel_kgps, idle_kgps, 1e-12);
  check_balance(&op);
  /* Friction: Heywood's FMEP at a curve node by hand. */
  double wn = 830 * RPM + (6230 - 830) * RPM * 20 / 48.0, k = wn / RPM / 1000;
  HEV_CHECK_REL(hev_engine_torque_friction_Nm(g, wn),
                1e5 * (0.97 + 0.15 * k + 0.05 * k * k) * 1.987e-3 / (4 * HEV_PI), 1e-12);
  /* Throttle interpolates friction to full load. */
  double tm = hev_engine_torque_max_Nm(g, w);
  HEV_CHECK_REL(hev_engine_torque_at_throttle(g, w, 0.0), -tf, 1e-15);
  HEV_CHECK_REL(hev_engine_torque_at_throttle(g, w, 1.0), tm, 1e-15);
  HEV_CHECK_REL(hev_engine_torque_at_throttle(g, w, 0.373), -tf + 0.373 * (tm + tf), 1e-14);
  /* Cut-off off: overrun keeps the Willans fuel, at least the idle rate
     (here 0.5 x the no-load fuel is below it, 0.7 x is above). */
  hev_engine_free(g);
  p.fuel_cut = 0;
  g = make(&p);
  HEV_CHECK_RC(hev_engine_eval(g, w, -0.5 * tf, &op), HEV_OK);
  assert_true((0.11 + 2.3e-4 * w) * 1e-3 * 0.5 < idle_kgps);
  HEV_CHECK_REL(op.fuel_kgps, idle_kgps, 1e-12);
  HEV_CHECK_RC(hev_engine_eval(g, w, -0.3 * tf, &op), HEV_OK);
  assert_true((0.11 + 2.3e-4 * w) * 1e-3 * 0.7 > idle_kgps);
  HEV_CHECK_REL(op.fuel_kgps, (0.11 + 2.3e-4 * w) * 1e-3 * 0.7, 1e-12);
  hev_engine_free(g);
}

/* Generic full-load curve (Jazar) by hand at a node. */
static void test_generic_curve(void **state) {
  (void)state;
  hev_engine_params p;
  base_params(&p);
  hev_engine *g = make(&p);
  double wr = 0.9 * 6230 * RPM, w = 830 * RPM + (6230 - 830) * RPM * 31 / 48.0, x = w / wr;
  HEV_CHECK_REL(hev_engine_torque_max_Nm(g, w), 73.6e3 / wr * (1 + x - x * x), 1e-12);
  HEV_CHECK_REL(hev_engine_power_max_W(g), 73.6e3, 1e-4); /* peak at the rated speed */
  hev_engine_free(g);
}

static void test_willans_hand(void **state) {
  (void)state;
  hev_engine_params p;
  base_params(&p);
  p.default_map = HEV_ENGINE_WILLANS;
  p.willans_e = 0.3617;
  p.willans_p0_W = 2.31e3;
  p.fuel = HEV_FUEL_DIESEL;
  hev_engine *g = make(&p);
  double w = 2417 * RPM, t = 71.3;
  hev_engine_op op;
  HEV_CHECK_RC(hev_engine_eval(g, w, t, &op), HEV_OK);
  HEV_CHECK_REL(op.fuel_W, (t * w + 2.31e3) / 0.3617, 1e-12);
  HEV_CHECK_REL(op.fuel_kgps, op.fuel_W / 42.8e6, 1e-12);
  check_balance(&op);
  HEV_CHECK_REL(hev_engine_params_of(g)->density_kgpm3, 832.0, 0);
  hev_engine_free(g);
}

static double bsfc_at(const hev_engine *g, double w, double t) {
  hev_engine_op op;
  hev_engine_eval(g, w, t, &op);
  check_balance(&op);
  return op.fuel_kgps / (t * w) * 3.6e9;
}

/* The best BSFC is the target to round-off (the grid is scaled to it), and
 * no point of a fine brute-force scan beats it by more than the best-point
 * scan's resolution. Also with a user target. */
static void test_default_maps(void **state) {
  (void)state;
  double want[] = {240, 220, 205, 231.7};
  for (int k = 0; k < 4; k++) {
    hev_engine_params p;
    base_params(&p);
    p.default_map = k < 3 ? k : HEV_ENGINE_ATKINSON;
    if (k == 2) p.fuel = HEV_FUEL_DIESEL;
    if (k == 3) p.bsfc_min_gpkWh = 231.7;
    hev_engine *g = make(&p);
    double w, t, b;
    hev_engine_best_point(g, &w, &t, &b);
    HEV_CHECK_REL(b, want[k], 1e-12);
    HEV_CHECK_REL(bsfc_at(g, w, t), b, 1e-12);
    double low = INFINITY;
    for (int i = 0; i <= 400; i++)
      for (int j = 1; j <= 200; j++) {
        double wi = (830 + 5400.0 * i / 400) * RPM, tj = hev_engine_torque_max_Nm(g, wi) * j / 200;
        low = fmin(low, bsfc_at(g, wi, tj));
      }
    if (!(low >= want[k] * (1 - 1e-4)))
      fail_msg("map %d: brute-force BSFC %g below the target %g", k, low, want[k]);
    hev_engine_free(g);
  }
}

/* Published maps put the best island at part load (60-85 % of full-load
 * torque) in the low-middle speed range (car SI ~ 1800-3000 rpm, diesel
 * ~ 1400-2500 rpm); BSFC rises toward full load (most at high speed), toward
 * low load and toward low speed. */
static void test_default_shape(void **state) {
  (void)state;
  for (int k = 0; k < 3; k++) {
    hev_engine_params p;
    base_params(&p);
    p.default_map = k;
    if (k == HEV_ENGINE_DIESEL) p.fuel = HEV_FUEL_DIESEL, p.speed_max_radps = 4500 * RPM;
    hev_engine *g = make(&p);
    double w, t, b;
    hev_engine_best_point(g, &w, &t, &b);
    double x = t / hev_engine_torque_max_Nm(g, w), lo = k == 2 ? 1400 : 1800, hi = k == 2 ? 2500 : 3000;
    if (!(x > 0.5 && x < 0.9)) fail_msg("map %d: best at %.0f %% of full load", k, 100 * x);
    if (!(w > lo * RPM && w < hi * RPM)) fail_msg("map %d: best at %.0f rpm", k, w / RPM);
    /* Toward full load: at the best speed, and more so at 85 % of max speed. */
    double tb = hev_engine_torque_max_Nm(g, w), wh = 0.85 * p.speed_max_radps;
    double th = hev_engine_torque_max_Nm(g, wh);
    assert_true(bsfc_at(g, w, tb) > b * 1.01);
    double rise_hi = bsfc_at(g, wh, th) / bsfc_at(g, wh, 0.8 * th);
    if (!(rise_hi > (k == 2 ? 1.0 : 1.05)))
      fail_msg("map %d: full load / 80 %% at %.0f rpm = %g", k, wh / RPM, rise_hi);
    assert_true(rise_hi > bsfc_at(g, w, tb) / bsfc_at(g, w, 0.8 * tb));
    /* Toward low load, at the best speed. */
    assert_true(bsfc_at(g, w, 0.5 * tb) > b);
    assert_true(bsfc_at(g, w, 0.25 * tb) > bsfc_at(g, w, 0.5 * tb));
    assert_true(bsfc_at(g, w, 0.1 * tb) > 1.5 * b);
    /* Toward low speed (heat loss) at the same load fraction. */
    double wl = 1000 * RPM;
    assert_true(bsfc_at(g, wl, x * hev_engine_torque_max_Nm(g, wl)) > b * 1.02);
    hev_engine_free(g);
  }
}

/* The hybrid's optimal line lies strictly below full load over the middle of
 * the power range (it reaches full load only near peak power). */
static void test_optimal_below_full_load(void **state) {
  (void)state;
  for (int k = 0; k < 3; k++) {
    hev_engine_params p;
    base_params(&p);
    p.default_map = k;
    if (k == HEV_ENGINE_DIESEL) p.fuel = HEV_FUEL_DIESEL, p.speed_max_radps = 4500 * RPM;
    hev_engine *g = make(&p);
    double pm = hev_engine_power_max_W(g);
    for (int n = 0; n <= 20; n++) {
      double pw = pm * (0.2 + 0.5 * n / 20), w, t;
      HEV_CHECK_RC(hev_engine_optimal_point(g, pw, &w, &t), HEV_OK);
      double x = t / hev_engine_torque_max_Nm(g, w);
      if (!(x < 0.92)) fail_msg("map %d: P %.1f kW at %.1f %% of full load", k, pw / 1e3, 100 * x);
    }
    hev_engine_free(g);
  }
}

/* Near the peak power the interpolated optimal line can ask for more torque
 * than the full load gives: the point then moves up in speed onto the full
 * load (hev_root_brent), to the lowest speed that carries the power. */
static void test_optimal_onto_full_load(void **state) {
  (void)state;
  int on_curve = 0;
  for (int k = 0; k < 4; k++) { /* the three built-in maps, a BSFC map */
    static hev_engine_params p;
    base_params(&p);
    if (k < 3) p.default_map = k;
    else { /* BSFC rising with speed: the line hugs the full load */
      bsfc_map(&p, 247.3);
      for (int i = 0; i < p.fuel_map.nx * p.fuel_map.ny; i++) p.fuel_map.z[i] += 31.7 * (i / p.fuel_map.ny);
    }
    if (k == HEV_ENGINE_DIESEL) p.fuel = HEV_FUEL_DIESEL, p.speed_max_radps = 4500 * RPM;
    hev_engine *g = make(&p);
    double pm = hev_engine_power_max_W(g);
    for (int n = 0; n < 400; n++) {
      double pw = pm * (0.02 + 0.9797 * n / 399), w, t;
      HEV_CHECK_RC(hev_engine_optimal_point(g, pw, &w, &t), HEV_OK);
      HEV_CHECK_REL(t * w, pw, 1e-12);
      double tmax = hev_engine_torque_max_Nm(g, w);
      if (!(t <= tmax * (1 + 1e-12))) fail_msg("map %d: %.6g N m above full load %.6g", k, t, tmax);
      if (t < tmax * (1 - 1e-9)) continue;
      on_curve++;
      double wl = w * (1 - 1e-9); /* a slower point would need more than the full load */
      if (!(pw / wl > hev_engine_torque_max_Nm(g, wl)))
        fail_msg("map %d: P %.1f kW at %.2f rad/s is not the lowest speed", k, pw / 1e3, w);
    }
    hev_engine_free(g);
  }
  if (on_curve == 0) fail_msg("no power put the optimal point on the full load");
}

/* Hand check of the built-in formula at grid nodes (bilinear exact there):
 * fuel = k (T + T_f + T_p) w r(x, u) l(T) / s(u), with s and r as
 * documented in engine.c (u_b 0.45, k_lo 0.22, k_hi 0.08; x_k 0.6, a_k 0.05
 * Atkinson / 0 SI; x_e 0.8, a_e 0.03 + 0.15 (u - 0.3)/0.7). SI only: the
 * throttling loss T_p = P (T_na - T) / (T_na + T_f + P), P = 1 bar x V_d /
 * (4 pi), T_na = min(T_max(w), 12 bar x V_d / (4 pi)), and the load term
 * l = 1 + 0.37 (T / T_ref)^2, T_ref = max(12 bar x V_d / (4 pi), 0.8 T_peak);
 * here V_d = 4 pi T_peak / 10 bar (no displacement given), so P = 0.1 T_peak
 * and T_ref = 1.2 T_peak. Ratios cancel the scale k. */
static double hand_s(double u) {
  double d = u < 0.45 ? (0.45 - u) / 0.45 : (u - 0.45) / 0.55;
  return 1 - (u < 0.45 ? 0.22 : 0.08) * d * d;
}

static double hand_q(double x, double x0) { return x > x0 ? (x - x0) * (x - x0) / ((1 - x0) * (1 - x0)) : 0; }

static double hand_fuel(const hev_engine *g, int si, double w, double t, double wr, double tpk) {
  double tm = hev_engine_torque_max_Nm(g, w), u = w / wr, x = t / tm;
  double tf = hev_engine_torque_friction_Nm(g, w);
  double ae = 0.03 + 0.15 * fmin(1, fmax(0, (u - 0.3) / 0.7));
  double r = 1 + (si ? 0 : 0.05) * hand_q(x, 0.6) + ae * hand_q(x, 0.8);
  double pp = 0.1 * tpk, tna = fmin(tm, 1.2 * tpk), xl = t / (1.2 * tpk);
  double tp = si && t < tna ? pp * (tna - t) / (tna + tf + pp) : 0;
  double l = si ? 1 + 0.37 * xl * xl : 1;
  return (t + tf + tp) * w * r * l / hand_s(u);
}

static void test_default_hand(void **state) {
  (void)state;
  for (int si = 0; si < 2; si++) {
    hev_engine_params p;
    base_params(&p);
    p.default_map = si ? HEV_ENGINE_SI : HEV_ENGINE_ATKINSON;
    hev_engine *g = make(&p);
    double wi = 830 * RPM, wm = 6230 * RPM, wr = 0.9 * wm, tpk = 0;
    for (int k = 0; k < 49; k++) { /* the generic curve's nodes (Jazar), its peak */
      double w = wi + (wm - wi) * k / 48, x = w / wr;
      tpk = fmax(tpk, 73.6e3 / wr * (1 + x - x * x));
    }
    double ws[] = {wi + (wm - wi) * 7 / 40, wi + (wm - wi) * 33 / 40};
    double ts[] = {tpk * 3 / 40, tpk * 9 / 40, tpk * 37 / 40};
    double ref = hand_fuel(g, si, ws[0], ts[0], wr, tpk);
    hev_engine_op op, op0;
    hev_engine_eval(g, ws[0], ts[0], &op0);
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 3; j++) {
        if (ts[j] > hev_engine_torque_max_Nm(g, ws[i])) continue;
        HEV_CHECK_RC(hev_engine_eval(g, ws[i], ts[j], &op), HEV_OK);
        HEV_CHECK_REL(op.fuel_W / op0.fuel_W, hand_fuel(g, si, ws[i], ts[j], wr, tpk) / ref, 1e-9);
      }
    hev_engine_free(g);
  }
}

/* Cylinder deactivation by hand at grid nodes: with the firing share z the
 * throttling loss is T_p = P (z (T_na + T_f) - T - T_f) / (T_na + T_f + P)
 * (>= 0) and the load term's x_l = T / (z T_ref); the map takes the lower
 * fuel of z = 1 and z = 0.5 within 1000-3000 rpm while T + T_f <= z (T_na +
 * T_f). Ratios to a full-load point (no deactivation there) cancel k. */
static double hand_fuel_z(const hev_engine *g, double w, double t, double wr, double tpk,
                          double z) {
  double tm = hev_engine_torque_max_Nm(g, w), u = w / wr, x = t / tm;
  double tf = hev_engine_torque_friction_Nm(g, w);
  double ae = 0.03 + 0.15 * fmin(1, fmax(0, (u - 0.3) / 0.7));
  double r = 1 + ae * hand_q(x, 0.8);
  double pp = 0.1 * tpk, tna = fmin(tm, 1.2 * tpk), xl = t / (z * 1.2 * tpk);
  double tp = fmax(0, pp * (z * (tna + tf) - t - tf) / (tna + tf + pp));
  return (t + tf + tp) * w * r * (1 + 0.37 * xl * xl) / hand_s(u);
}

static void test_deactivation_hand(void **state) {
  (void)state;
  hev_engine_params p;
  base_params(&p);
  p.deactivation_share = 0.5;
  p.deactivation_speed_min_radps = 1000 * RPM;
  p.deactivation_speed_max_radps = 3000 * RPM;
  hev_engine *g = make(&p);
  double wi = 830 * RPM, wm = 6230 * RPM, wr = 0.9 * wm, tpk = 0;
  for (int k = 0; k < 49; k++) {
    double w = wi + (wm - wi) * k / 48, x = w / wr;
    tpk = fmax(tpk, 73.6e3 / wr * (1 + x - x * x));
  }
  double w_in = wi + (wm - wi) * 7 / 40, w_out = wi + (wm - wi) * 33 / 40; /* 1775, 5285 rpm */
  double t_lo = tpk * 3 / 40, t_mid = tpk * 9 / 40, t_hi = tpk * 37 / 40;
  hev_engine_op op, ref;
  hev_engine_eval(g, w_in, t_hi, &ref);
  double h_ref = hand_fuel_z(g, w_in, t_hi, wr, tpk, 1.0);
  /* deactivated at light load inside the window: less fuel than all firing */
  for (int j = 0; j < 2; j++) {
    double t = j ? t_mid : t_lo, h1 = hand_fuel_z(g, w_in, t, wr, tpk, 1.0);
    double h05 = hand_fuel_z(g, w_in, t, wr, tpk, 0.5);
    assert_true(h05 < 0.97 * h1);
    hev_engine_eval(g, w_in, t, &op);
    HEV_CHECK_REL(op.fuel_W / ref.fuel_W, h05 / h_ref, 1e-9);
    check_balance(&op);
  }
  /* outside the speed window: every cylinder fires */
  hev_engine_eval(g, w_out, t_lo, &op);
  HEV_CHECK_REL(op.fuel_W / ref.fuel_W, hand_fuel_z(g, w_out, t_lo, wr, tpk, 1.0) / h_ref, 1e-9);
  hev_engine_free(g);
  hev_err e;
  p.default_map = HEV_ENGINE_ATKINSON;
  assert_int_equal(hev_engine_params_check(&p, &e), HEV_EINVAL);
  assert_non_null(strstr(e.msg, "engine.deactivation_share"));
  p.default_map = HEV_ENGINE_SI;
  p.deactivation_speed_max_radps = 900 * RPM;
  assert_int_equal(hev_engine_params_check(&p, &e), HEV_EINVAL);
  assert_non_null(strstr(e.msg, "engine.deactivation_speed_max_rpm"));
}

/* Knock-limited spark timing at low speed (engine.knock_low_speed a_n) by
 * hand at grid nodes: the fuel excess r = 1 + a_e q(x, 0.8) gains a_n w(u)
 * q(x, 0.5), w(u) = 1 at u = w / w_rated <= 0.25 falling linearly to 0 at
 * 0.35, so against the same engine without it the fuel is (r + a_n w(u)
 * q(x, 0.5)) / r, each relative to a point above 0.35 x rated speed (the
 * best-BSFC scale k, which the term may move, cancels). */
static void test_knock_low_speed_hand(void **state) {
  (void)state;
  hev_engine_params p;
  base_params(&p);
  hev_engine *g0 = make(&p);
  p.knock_low_speed = 0.173;
  hev_engine *g = make(&p);
  double wi = 830 * RPM, wm = 6230 * RPM, wr = 0.9 * wm, tpk = 0;
  for (int k = 0; k < 49; k++) {
    double w = wi + (wm - wi) * k / 48, x = w / wr;
    tpk = fmax(tpk, 73.6e3 / wr * (1 + x - x * x));
  }
  /* 1235 rpm (u 0.220, full weight), 1640 rpm (u 0.2925, weight 0.575),
     2045 rpm (u 0.365, none); torques at 0.55-0.95 of full load there */
  int ks[] = {3, 6, 9}, js[] = {19, 23, 27, 31};
  int seen = 0;
  double w_ref = wi + (wm - wi) * 12 / 40, t_ref = tpk * 20 / 40; /* u 0.437 */
  hev_engine_op ref, ref0;
  HEV_CHECK_RC(hev_engine_eval(g, w_ref, t_ref, &ref), HEV_OK);
  HEV_CHECK_RC(hev_engine_eval(g0, w_ref, t_ref, &ref0), HEV_OK);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 4; j++) {
      double w = wi + (wm - wi) * ks[i] / 40, t = tpk * js[j] / 40;
      double tm = hev_engine_torque_max_Nm(g, w), x = t / tm, u = w / wr;
      if (t > tm) continue;
      double ae = 0.03 + 0.15 * fmin(1, fmax(0, (u - 0.3) / 0.7)), r = 1 + ae * hand_q(x, 0.8);
      double wt = fmin(1, fmax(0, (0.35 - u) / 0.1));
      hev_engine_op op, op0;
      HEV_CHECK_RC(hev_engine_eval(g, w, t, &op), HEV_OK);
      HEV_CHECK_RC(hev_engine_eval(g0, w, t, &op0), HEV_OK);
      HEV_CHECK_REL((op.fuel_W / ref.fuel_W) / (op0.fuel_W / ref0.fuel_W),
                    (r + 0.173 * wt * hand_q(x, 0.5)) / r, 1e-9);
      check_balance(&op);
      seen += wt > 0 && x > 0.6;
    }
  assert_true(seen >= 4);
  hev_engine_free(g);
  hev_engine_free(g0);
  hev_err e;
  p.default_map = HEV_ENGINE_ATKINSON;
  assert_int_equal(hev_engine_params_check(&p, &e), HEV_EINVAL);
  assert_non_null(strstr(e.msg, "engine.knock_low_speed"));
}

/* The SI map against the EPA ALPHA map of the 2014 Mazda 2.0 L SKYACTIV-G
 * (CaribouTuning/ecu-lab-edits-by-Caribou-, data/realism/epa/mz20.csv,
 * commit 225e860): with the ratings path's friction (0.65 x Barnes-Moss)
 * and 2.0 L, the fuel rate relative to the one at 2000 rpm / 59.9 N m
 * (0.9074 g/s) within 4 % at 1000-3000 rpm from 2 to 8 bar (the map's own
 * LHV and peak cancel in the ratios). */
static void test_si_alpha_mazda(void **state) {
  (void)state;
  hev_engine_params p;
  base_params(&p);
  p.power_W = 115.6e3;
  p.speed_rated_radps = 6000 * RPM;
  p.speed_max_radps = 6500 * RPM;
  p.speed_idle_radps = 700 * RPM;
  p.displacement_m3 = 2.0e-3;
  p.friction.n = 12;
  for (int k = 0; k < 12; k++) {
    double w = (700 + 5800.0 * k / 11) * RPM, kr = w / RPM / 1000;
    p.friction.x[k] = w;
    p.friction.y[k] = 0.65 * 1e5 * (0.97 + 0.15 * kr + 0.05 * kr * kr) * 2.0e-3 / (4 * HEV_PI);
  }
  hev_engine *g = make(&p);
  static const double pts[][3] = {
      {998.4, 19.92, 0.2491},  {998.4, 49.98, 0.4076},  {998.4, 79.91, 0.5939},
      {1493.3, 29.90, 0.4440}, {1493.3, 69.92, 0.7626}, {1493.3, 99.98, 1.0411},
      {1997.1, 29.90, 0.5917}, {1997.1, 89.87, 1.2659}, {1997.1, 129.65, 1.8082},
      {2495.4, 39.88, 0.8812}, {2495.4, 79.91, 1.4356}, {2995.0, 49.98, 1.2319},
      {2995.0, 99.98, 2.1063}};
  hev_engine_op op0, op;
  hev_engine_eval(g, 1997.1 * RPM, 59.94, &op0);
  for (size_t k = 0; k < sizeof pts / sizeof pts[0]; k++) {
    hev_engine_eval(g, pts[k][0] * RPM, pts[k][1], &op);
    double r = (op.fuel_kgps / op0.fuel_kgps) / (pts[k][2] / 0.9074);
    if (!(fabs(r - 1) < 0.04))
      fail_msg("%.0f rpm %.1f N m: fuel ratio %.4f of the ALPHA map's", pts[k][0], pts[k][1], r);
  }
  hev_engine_free(g);
}

static double brute_min_fuel(const hev_engine *g, double pw) {
  double best = INFINITY;
  for (int i = 0; i <= 5000; i++) {
    double w = (830 + 5400.0 * i / 5000) * RPM, t = pw / w;
    if (t > hev_engine_torque_max_Nm(g, w)) continue;
    hev_engine_op op;
    hev_engine_eval(g, w, t, &op);
    best = fmin(best, op.fuel_W);
  }
  return best;
}

static void test_optimal_line(void **state) {
  (void)state;
  static hev_engine_params p;
  for (int variant = 0; variant < 2; variant++) {
    base_params(&p);
    if (variant) bsfc_map(&p, 251.7), p.fuel_map.z[9] = 231.4, p.fuel_map.z[22] = 226.9;
    hev_engine *g = make(&p);
    double pws[] = {4.37e3, 11.9e3, 23.3e3, 41.7e3, 66.1e3};
    for (int k = 0; k < 5; k++) {
      double w, t;
      HEV_CHECK_RC(hev_engine_optimal_point(g, pws[k], &w, &t), HEV_OK);
      HEV_CHECK_REL(t * w, pws[k], 1e-12);
      assert_true(t <= hev_engine_torque_max_Nm(g, w) * (1 + 1e-12));
      hev_engine_op op;
      hev_engine_eval(g, w, t, &op);
      double best = brute_min_fuel(g, pws[k]);
      /* Table of 101 powers x 400 speeds against 5000 speeds. */
      if (!(op.fuel_W <= best * 1.003 && op.fuel_W >= best * (1 - 1e-3)))
        fail_msg("P %g: optimal fuel %g W, brute force %g W", pws[k], op.fuel_W, best);
    }
    double w, t;
    HEV_CHECK_RC(hev_engine_optimal_point(g, 1.2 * hev_engine_power_max_W(g), &w, &t), HEV_ELIMIT);
    HEV_CHECK_REL(t * w, hev_engine_power_max_W(g), 1e-12);
    HEV_CHECK_RC(hev_engine_optimal_point(g, 0, &w, &t), HEV_OK);
    HEV_CHECK_REL(w, 830 * RPM, 1e-15);
    HEV_CHECK_REL(t, 0, 0);
    hev_engine_free(g);
  }
}

static void expect_error(const hev_engine_params *p, const char *key) {
  hev_engine *g = NULL;
  hev_err e;
  int rc = hev_engine_new(p, &g, &e);
  if (rc != HEV_EINVAL) fail_msg("rc %d, want EINVAL (%s)", rc, key);
  assert_null(g);
  if (!strstr(e.msg, key)) fail_msg("message '%s' does not name '%s'", e.msg, key);
}

static void test_rejects(void **state) {
  (void)state;
  static hev_engine_params p;
  base_params(&p);
  p.power_W = NAN;
  expect_error(&p, "engine.power_kW");
  base_params(&p);
  p.speed_idle_radps = 7000 * RPM;
  expect_error(&p, "engine.speed_max_rpm");
  base_params(&p);
  p.speed_rated_radps = 7000 * RPM;
  expect_error(&p, "engine.speed_rated_rpm");
  base_params(&p);
  p.default_map = HEV_ENGINE_WILLANS;
  expect_error(&p, "engine.willans_e");
  base_params(&p);
  p.bsfc_min_gpkWh = 60; /* below the thermodynamic limit */
  expect_error(&p, "engine.bsfc_min_gpkWh");
  base_params(&p);
  bsfc_map(&p, 247.3);
  p.fuel_map.y[0] = 0;
  expect_error(&p, "engine.fuel_map");
  base_params(&p);
  bsfc_map(&p, 247.3);
  p.fuel_map.z[5] = -1;
  expect_error(&p, "engine.fuel_map");
  base_params(&p);
  bsfc_map(&p, 70.0); /* 118 % efficient */
  expect_error(&p, "engine.fuel_map");
  base_params(&p);
  p.full_load.n = 3;
  p.full_load.x[0] = 100, p.full_load.x[1] = 50, p.full_load.x[2] = 600;
  expect_error(&p, "engine.full_load");
  base_params(&p);
  p.friction.n = 2;
  p.friction.x[0] = 100, p.friction.x[1] = 600;
  p.friction.y[0] = -1;
  expect_error(&p, "engine.friction");
  hev_engine_free(NULL);
}

/* The optimal line's golden section (engine.c refine_speed, 30 steps on the
 * scan's bracket, kept: changing it would move every hybrid's results) against
 * GSL's Brent minimizer on the same bracket (issue 18): the same least fuel
 * power to 1e-9 and the speed within 1e-3 of a scan step. Powers at the
 * table's nodes (k x peak / 100), where the line is the search's result. */
struct fuel_pw {
  const hev_engine *g;
  double pw;
};

static double fuel_pw_fn(double w, void *p) {
  const struct fuel_pw *f = p;
  double t = f->pw / w;
  if (t > hev_engine_torque_max_Nm(f->g, w)) return HUGE_VAL;
  hev_engine_op op;
  hev_engine_eval(f->g, w, t, &op);
  return op.fuel_W;
}

static void test_golden_vs_gsl(void **state) {
  (void)state;
  static hev_engine_params p;
  base_params(&p);
  hev_engine *g = make(&p);
  const hev_engine_params *q = hev_engine_params_of(g);
  double wi = q->speed_idle_radps, wm = q->speed_max_radps, step = (wm - wi) / 64;
  int ks[] = {7, 23, 41, 66}, checked = 0;
  gsl_min_fminimizer *m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  for (int j = 0; j < 4; j++) {
    struct fuel_pw f = {g, ks[j] * (hev_engine_power_max_W(g) / 100)};
    double w, t, best = HUGE_VAL, wb = wi;
    HEV_CHECK_RC(hev_engine_optimal_point(g, f.pw, &w, &t), HEV_OK);
    for (int i = 0; i <= 64; i++) {
      double x = wi + step * i, y = fuel_pw_fn(x, &f);
      if (y < best) best = y, wb = x;
    }
    double a = fmax(wi, wb - step), b = fmin(wm, wb + step);
    if (!(best < fuel_pw_fn(a, &f) && best < fuel_pw_fn(b, &f))) continue;
    gsl_function F = {fuel_pw_fn, &f};
    assert_int_equal(gsl_min_fminimizer_set(m, &F, wb, a, b), GSL_SUCCESS);
    for (int it = 0; it < 200; it++) {
      gsl_min_fminimizer_iterate(m);
      if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(m), gsl_min_fminimizer_x_upper(m), 0,
                                1e-12) == GSL_SUCCESS)
        break;
    }
    double w_gsl = gsl_min_fminimizer_x_minimum(m);
    HEV_CHECK_REL(fuel_pw_fn(w, &f), fuel_pw_fn(w_gsl, &f), 1e-9);
    HEV_CHECK_ABS(w, w_gsl, 1e-3 * step);
    checked++;
  }
  assert_true(checked >= 3);
  gsl_min_fminimizer_free(m);
  hev_engine_free(g);
}

/* hev__engine_power_speeds: every speed (a fine scan and the breakpoints)
 * where the full load makes p (1 - 1e-9) or more lies inside the interval
 * it gives, for the three built-in maps' generic curve and a table whose
 * power peaks inside a cell (t = 150 - (90/350)(w - 300) N m on
 * 300..650 rad/s: peak 50.16 kW at 441.7 rad/s, between the nodes'
 * 45.0 / 39.0 kW); at full power the interval is a small part of
 * idle..max (the table: exactly its peak's cell), and above it empty. */
static void check_power_speeds(const hev_engine *g, double wi, double wm, double p, int *hits) {
  double lo, hi;
  hev__engine_power_speeds(g, p, &lo, &hi);
  for (int n = 0; n <= 200000; n++) {
    double w = wi + (wm - wi) * n / 200000.0;
    if (hev_engine_torque_max_Nm(g, w) * w < p * (1 - 1e-9)) continue;
    (*hits)++;
    if (!(w >= lo && w <= hi)) fail_msg("P %.6g W at %.9g rad/s outside [%.9g, %.9g]", p, w, lo, hi);
  }
}

static void test_power_speeds(void **state) {
  (void)state;
  for (int k = 0; k < 4; k++) {
    static hev_engine_params p;
    base_params(&p);
    if (k < 3) p.default_map = k;
    else {
      p.full_load.n = 3;
      p.full_load.x[0] = 80, p.full_load.x[1] = 300, p.full_load.x[2] = 650;
      p.full_load.y[0] = 100, p.full_load.y[1] = 150, p.full_load.y[2] = 60;
      double k1 = 90.0 / 350, wv = (150 + 300 * k1) / (2 * k1);
      p.power_W = (150 - k1 * (wv - 300)) * wv;
      p.speed_max_radps = 650;
      assert_true(fabs(wv - 441.6667) < 1e-3 && fabs(p.power_W - 50160.7) < 1);
    }
    hev_engine *g = make(&p);
    double wi = p.speed_idle_radps, wm = p.speed_max_radps, pm = hev_engine_power_max_W(g);
    int hits = 0;
    for (int i = 0; i < 5; i++) check_power_speeds(g, wi, wm, pm * (0.5 + 0.125 * i), &hits);
    double lo, hi;
    hev__engine_power_speeds(g, pm, &lo, &hi);
    /* the generic curves: a small part; the table: its peak's cell (the hull is by piece) */
    if (!(lo <= hi && (k < 3 ? hi - lo < 0.3 * (wm - wi) : lo == 300 && hi == 650)))
      fail_msg("map %d: full power's speeds [%.6g, %.6g] of %.6g..%.6g", k, lo, hi, wi, wm);
    hev__engine_power_speeds(g, pm * 1.01, &lo, &hi);
    assert_true(lo > hi);
    assert_true(hits > 1000);
    hev_engine_free(g);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bsfc_hand),     cmocka_unit_test(test_rate_map_and_cutoff),
      cmocka_unit_test(test_generic_curve), cmocka_unit_test(test_willans_hand),
      cmocka_unit_test(test_default_maps),  cmocka_unit_test(test_default_shape),
      cmocka_unit_test(test_optimal_below_full_load),
      cmocka_unit_test(test_optimal_onto_full_load), cmocka_unit_test(test_default_hand),
      cmocka_unit_test(test_optimal_line),  cmocka_unit_test(test_si_alpha_mazda),
      cmocka_unit_test(test_knock_low_speed_hand),
      cmocka_unit_test(test_rejects),       cmocka_unit_test(test_golden_vs_gsl),       cmocka_unit_test(test_deactivation_hand),
      cmocka_unit_test(test_power_speeds),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
