/* The PMSM envelope's golden section (pmsm.c envelope: a 400-point scan of
 * i_d, then 120 golden steps, kept: it runs at every step of a forward run
 * with PMSM dynamics) against GSL's golden-section minimizer on the same
 * bracket (issue 18): the same most torque to 1e-12 (7 points of field
 * weakening, motoring) on the seed motor and a salient one. Not GSL's Brent: the
 * maximum sits on the kink where the current limit meets the voltage limit,
 * and Brent's parabolic steps stall there (seed motor, 1.137 x base speed:
 * a bracket still 1e-7 A wide after 200 iterations, torque 3.7e-10 short). */
#include "core/testutil.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "component/pmsm.c"

struct tdir {
  const hev_pmsm_params *p;
  double wm, vmax;
  int s;
};

static double neg_t_fn(double id, void *q) {
  const struct tdir *c = q;
  double iq;
  return -t_dir(c->p, id, c->wm, c->vmax, c->s, &iq);
}

static void check(const hev_pmsm_params *p, double vdc, int *checked) {
  gsl_min_fminimizer *m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_goldensection);
  double wb = hev_pmsm_base_speed_radps(p, vdc), imax = p->current_max_A;
  for (int s = 1; s <= 1; s++) {
    for (double f = 1.137; f < 3.0; f += 0.3719) {
      struct tdir c = {p, f * wb, p->voltage_factor * vdc, s};
      double id, iq, t = hev_pmsm_torque_max_Nm(p, c.wm, vdc, s, &id, &iq);
      if (!(t > 0)) continue;
      int kb = 0;
      double best = HUGE_VAL;
      for (int k = 0; k <= 400; k++) {
        double y = neg_t_fn(-imax * k / 400, &c);
        if (y < best) best = y, kb = k;
      }
      if (kb == 0 || kb == 400) continue; /* an end: no bracket for a minimizer */
      double lo = -imax * (kb + 1) / 400, hi = -imax * (kb - 1) / 400, x0 = -imax * kb / 400;
      if (!(best < neg_t_fn(lo, &c) && best < neg_t_fn(hi, &c))) continue;
      gsl_function F = {neg_t_fn, &c};
      assert_int_equal(gsl_min_fminimizer_set(m, &F, x0, lo, hi), GSL_SUCCESS);
      int it = 0, st = GSL_SUCCESS;
      for (; it < 400 && st == GSL_SUCCESS; it++) {
        st = gsl_min_fminimizer_iterate(m);
        if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(m), gsl_min_fminimizer_x_upper(m),
                                  1e-13 * imax, 0) == GSL_SUCCESS)
          break;
      }
      double t_gsl = -gsl_min_fminimizer_f_minimum(m);
      HEV_CHECK_REL(t, t_gsl, 1e-12);
      HEV_CHECK_ABS(id, gsl_min_fminimizer_x_minimum(m), 1e-5 * imax);
      (*checked)++;
    }
  }
  gsl_min_fminimizer_free(m);
}

static void test_envelope_vs_gsl(void **state) {
  (void)state;
  hev_pmsm_params p = hev_pmsm_params_default();
  int checked = 0;
  check(&p, 300.0, &checked);
  p.ld_H = 8.1e-3, p.lq_H = 17.3e-3, p.current_max_A = 13.7;
  check(&p, 287.3, &checked);
  assert_true(checked >= 6);
}

/* The envelope as it was before its scan stopped early (every one of the
 * 401 points, then pmsm.c's golden refine): the pruned one must give the
 * same torque and currents bit for bit. */
static double full_envelope(const hev_pmsm_params *p, double wm, double vmax, int s, double *id,
                            double *iq) {
  enum { N = 400 };
  double imax = p->current_max_A, best = -1, q;
  int kb = 0;
  for (int k = 0; k <= N; k++) {
    double t = t_dir(p, -imax * k / N, wm, vmax, s, &q);
    if (t > best) best = t, kb = k;
  }
  if (best < 0) return -1;
  return refine(p, wm, vmax, s, kb, N, id, iq);
}

static int same(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* The seed (surface) motor, a salient one (L_d < L_q) and one with L_d > L_q. */
static void three_machines(hev_pmsm_params m[3]) {
  for (int j = 0; j < 3; j++) m[j] = hev_pmsm_params_default();
  m[1].ld_H = 8.1e-3, m[1].lq_H = 17.3e-3, m[1].current_max_A = 13.7;
  m[2].ld_H = 12.9e-3, m[2].lq_H = 10.7e-3;
}

/* Pruned against full scan: surface, salient (L_d < L_q) and L_d > L_q
 * machines, both signs, from rest to 3.3 x base speed (un-round steps) at
 * two bus voltages; counts the points where the scan stopped at id = 0
 * and in field weakening, so both shortcuts are exercised. */
static void test_envelope_pruned_identical(void **state) {
  (void)state;
  hev_pmsm_params m[3];
  three_machines(m);
  int n = 0, at0 = 0, weak = 0;
  for (int j = 0; j < 3; j++)
    for (double vdc = 47.3; vdc < 400; vdc += 251.9) {
      double wb = hev_pmsm_base_speed_radps(&m[j], vdc), vmax = m[j].voltage_factor * vdc;
      for (int s = -1; s <= 1; s += 2)
        for (double f = 0; f < 3.3; f += 0.01731) {
          hev_pmsm_env env;
          double id, iq, wm = f * wb, t = full_envelope(&m[j], wm, vmax, s, &id, &iq);
          hev_pmsm_envelope(&m[j], wm, vdc, s, &env);
          assert_true(same(env.torque_Nm, t));
          if (t < 0) continue;
          assert_true(same(env.id_A, id) && same(env.iq_A, iq));
          n++;
          if (id == 0) at0++;
          else weak++;
        }
    }
  assert_true(n > 1000 && at0 > 200 && weak > 200);
}

/* scan_best (the scan's result shown without the scan) against the full
 * scan's first best point and torque, on the machines and speeds of the
 * test above; t_dir_bound at least every scan point's t_dir in its
 * interval (intervals of 1 to 97 points). It must succeed in field
 * weakening, where the scan is long. */
static void test_scan_best_identical(void **state) {
  (void)state;
  hev_pmsm_params m[3];
  three_machines(m);
  int shown = 0, weak = 0, bounds = 0;
  for (int j = 0; j < 3; j++)
    for (double vdc = 47.3; vdc < 400; vdc += 251.9) {
      double wb = hev_pmsm_base_speed_radps(&m[j], vdc), vmax = m[j].voltage_factor * vdc;
      double imax = m[j].current_max_A, lmax = fmax(lam(&m[j], 0.0), lam(&m[j], -imax));
      for (int s = -1; s <= 1; s += 2)
        for (double f = 0; f < 3.3; f += 0.01731) {
          double wm = f * wb, t[401], best = -1, q, tb;
          int kb = 0, k2;
          for (int k = 0; k <= 400; k++) {
            t[k] = t_dir(&m[j], -imax * k / 400, wm, vmax, s, &q);
            if (t[k] > best) best = t[k], kb = k;
          }
          for (int ka = 0; ka <= 400; ka += 37) {
            int kz = ka + (ka * 7) % 97 > 400 ? 400 : ka + (ka * 7) % 97;
            double bd = t_dir_bound(&m[j], -imax * kz / 400, -imax * ka / 400, wm, vmax, s), mx = -1;
            for (int k = ka; k <= kz; k++) mx = fmax(mx, t[k]);
            assert_true(bd >= mx);
            bounds++;
          }
          if (!scan_best(&m[j], wm, vmax, s, lmax, 400, &k2, &tb)) continue;
          assert_int_equal(k2, kb);
          assert_true(same(tb, best));
          shown++;
          if (kb > 1) weak++;
        }
    }
  assert_true(shown > 1900 && weak > 1100 && bounds > 25000);
}

/* weaken as it was (the scan from the law point), against which the
 * shortcut's weaken must agree bit for bit. */
static int weaken_scan(const hev_pmsm_params *p, double t, double id0, double wm, double vmax,
                       double *id, double *iq) {
  enum { N = 400 };
  double imax = p->current_max_A, prev = id0, q;
  for (int k = 1; k <= N; k++) {
    double x = id0 + (-imax - id0) * k / N;
    if (lam(p, x) <= 0) return 0;
    if (excess_pos(p, t, x, wm, vmax)) {
      prev = x;
      continue;
    }
    struct excess_at c = {p, t, wm, vmax};
    double r, lo = x;
    hev_root_brent(excess_fn, &c, x, prev, 1e-14, &r, &lo, NULL);
    if (!(excess(p, t, lo, wm, vmax, &q) <= 0)) lo = x;
    *id = lo;
    excess(p, t, lo, wm, vmax, iq);
    return 1;
  }
  return 0;
}

/* weaken with weak_first against the scan: the seed (surface) motor at two
 * bus voltages, 0.9-3.3 x base speed, torques from 3 % of the envelope's
 * to just above it, both signs; the salient machine takes the scan. Counts
 * where weak_first showed the first point and where it showed there is
 * none, so both are exercised. */
static void test_weaken_identical(void **state) {
  (void)state;
  hev_pmsm_params m[2] = {hev_pmsm_params_default(), hev_pmsm_params_default()};
  m[1].ld_H = 8.1e-3, m[1].lq_H = 17.3e-3, m[1].current_max_A = 13.7;
  int shown = 0, none = 0, n = 0;
  for (int j = 0; j < 2; j++)
    for (double vdc = 47.3; vdc < 400; vdc += 251.9)
      for (double f = 0.9; f < 3.3; f += 0.0731)
        for (int s = -1; s <= 1; s += 2) {
          double wm = f * hev_pmsm_base_speed_radps(&m[j], vdc), vmax = m[j].voltage_factor * vdc;
          double te = hev_pmsm_torque_max_Nm(&m[j], wm, vdc, s, NULL, NULL);
          for (double g = 0.0313; g < 1.01; g += 0.0497) {
            double t = g * te, lid, liq, id1 = 0, iq1 = 0, id2 = 0, iq2 = 0;
            if (g > 0.99) t = te; /* the pedal at the floor: the envelope's own torque */
            law_point(&m[j], t, &lid, &liq);
            if (!excess_pos(&m[j], t, lid, wm, vmax)) continue;
            int r1 = weaken(&m[j], t, lid, wm, vmax, &id1, &iq1);
            int r2 = weaken_scan(&m[j], t, lid, wm, vmax, &id2, &iq2);
            assert_int_equal(r1, r2);
            assert_true(same(id1, id2) && same(iq1, iq2));
            int k = weak_first(&m[j], t, lid, wm, vmax, 400);
            n++;
            if (k > 400) none++;
            else if (k > 0) shown++;
          }
        }
  assert_true(n > 2000 && shown > 500 && none > 500);
}

/* over(): the squared test's answer is hypot's on both sides of the limit
 * within a few ulps (where it falls back) and far from it. */
static void test_over_matches_hypot(void **state) {
  (void)state;
  double lim = 27.7128129211020366;
  for (int k = -40; k <= 40; k++) {
    for (double ang = 0.1234; ang < 6.3; ang += 0.9871) {
      double r = lim * (1 + k * 1.37e-15) * (k % 7 == 0 ? 1 + k * 1e-3 : 1);
      double a = r * cos(ang), b = r * sin(ang);
      assert_int_equal(over(a, b, lim, 0), hypot(a, b) > lim);
      assert_int_equal(over(a, b, lim, 1), hypot(a, b) / lim > 1);
    }
  }
  assert_int_equal(over(0, 0, 0, 0), 0);
  assert_int_equal(over(1e-300, 0, 0, 0), 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_envelope_vs_gsl),
                                     cmocka_unit_test(test_envelope_pruned_identical),
                                     cmocka_unit_test(test_scan_best_identical),
                                     cmocka_unit_test(test_weaken_identical),
                                     cmocka_unit_test(test_over_matches_hypot)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
