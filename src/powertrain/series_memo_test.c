/* The series hybrid's engine-generator point for a bus power (series.c
 * eg_for_bus: the last request's point kept, the regula falsi's end values
 * taken once at creation) against the reference, the whole search run on
 * each request (eg_for_bus keeps the search's last point when that is the
 * answer): the same bits for repeated, alternating and new requests,
 * and the end values equal to the engine-generator at 0 and at its maximum. */
#include "core/testutil.h"

#include <math.h>
#include <stdlib.h>

#include "hevsim/root.h"

#define hev_pt_series test_pt_series
#include "powertrain/series.c"
#undef hev_pt_series

static double ref_mech_for_bus(const series *s, double target) {
  double a = 0.0, b = s->p_mech_max_W, fa = eg_bus_W(s, a) - target, fb = eg_bus_W(s, b) - target;
  if (fa >= 0.0) return a;
  if (fb <= 0.0) return b;
  int side = 0;
  for (int i = 0; i < 60 && b - a > 1e-6; i++) {
    double c = b - fb * (b - a) / (fb - fa), fc = eg_bus_W(s, c) - target;
    if (fabs(fc) < 1e-7) return c;
    if ((fc > 0) == (fb > 0)) {
      b = c, fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c, fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (a + b);
}

static void same(double a, double b, const char *what, double target) {
  if (!(a == b)) fail_msg("%s for %.17g W: %.17g vs reference %.17g", what, target, a, b);
}

static void test_memo_matches_reference(void **state) {
  (void)state;
  hev_vehicle_params *v = malloc(sizeof *v);
  hev_err e;
  if (hev_vehicle_builtin("series-lecture", v, &e)) fail_msg("%s", e.msg);
  void *p;
  if (series_create(v, &p, &e)) fail_msg("%s", e.msg);
  series *s = p;
  same(s->eg_zero_W, eg_bus_W(s, 0.0), "end value at 0", 0.0);
  same(s->eg_max_W, eg_bus_W(s, s->p_mech_max_W), "end value at the maximum", 0.0);
  const double targets[] = {-500.0, 0.0, 1234.5, 1234.5, 9876.0, 1234.5, 20000.0, 20000.0,
                            s->eg_set_W, s->eg_set_W, s->eg_max_W, 2 * s->eg_max_W, -0.0, 777.7};
  for (size_t i = 0; i < sizeof targets / sizeof targets[0]; i++) {
    hev_engine_op eo, ro;
    hev_motor_op go, rg;
    eg_for_bus(s, targets[i], &eo, &go);
    eg_point(s, ref_mech_for_bus(s, targets[i]), &ro, &rg);
    same(eo.fuel_W, ro.fuel_W, "fuel power", targets[i]);
    same(eo.torque_Nm, ro.torque_Nm, "engine torque", targets[i]);
    same(eo.omega_radps, ro.omega_radps, "engine speed", targets[i]);
    same(go.elec_W, rg.elec_W, "generator power", targets[i]);
    same(go.loss_W, rg.loss_W, "generator loss", targets[i]);
    assert_int_equal(go.clipped, rg.clipped);
  }
  /* 301 new requests over the whole range (and beyond): the search's kept
     point is the point of its answer, bit for bit */
  int kept = 0;
  for (int i = 0; i <= 300; i++) {
    double target = s->eg_zero_W - 731.3 + (1.07 * s->eg_max_W - s->eg_zero_W + 731.3) * i / 300.0;
    hev_engine_op eo, ro;
    hev_motor_op go, rg;
    int have;
    double pw = mech_for_bus(s, target, &eo, &go, &have);
    eg_for_bus(s, target, &ro, &rg);
    same(pw, ref_mech_for_bus(s, target), "engine power", target);
    if (have) kept++, same(eo.fuel_W, ro.fuel_W, "kept fuel power", target),
              same(go.elec_W, rg.elec_W, "kept generator power", target);
    eg_point(s, pw, &ro, &rg);
    same(eo.fuel_W * have, ro.fuel_W * have, "answer's fuel power", target);
    same(go.elec_W * have, rg.elec_W * have, "answer's generator power", target);
  }
  assert_true(kept > 100);
  series_destroy(s);
  free(v);
}

/* The regula falsi (mech_for_bus, kept in the step: GSL's Brent would move
 * the series results by its tighter tolerance) against GSL's Brent on the
 * same equation, bus power(p) = target (issue 18): the engine powers within
 * the falsi's 1e-6 W bracket (or 1e-7 W of bus power), for un-round targets
 * between the ends. */
struct bus_gap {
  const series *s;
  double target;
};

static double bus_gap_fn(double p, void *q) {
  const struct bus_gap *g = q;
  return eg_bus_W(g->s, p) - g->target;
}

static void test_falsi_vs_gsl(void **state) {
  (void)state;
  hev_vehicle_params *v = malloc(sizeof *v);
  hev_err e;
  if (hev_vehicle_builtin("series-lecture", v, &e)) fail_msg("%s", e.msg);
  void *p;
  if (series_create(v, &p, &e)) fail_msg("%s", e.msg);
  series *s = p;
  const double shares[] = {0.0213, 0.1379, 0.4441, 0.6917, 0.9383};
  for (int i = 0; i < 5; i++) {
    struct bus_gap g = {s, s->eg_zero_W + shares[i] * (s->eg_max_W - s->eg_zero_W)};
    hev_engine_op eo;
    hev_motor_op go;
    int have;
    double root, hand = mech_for_bus(s, g.target, &eo, &go, &have);
    HEV_CHECK_RC(hev_root_brent(bus_gap_fn, &g, 0.0, s->p_mech_max_W, 1e-14, &root, NULL, NULL), HEV_OK);
    if (!(fabs(hand - root) <= 1e-6 || fabs(bus_gap_fn(hand, &g)) <= 1e-7))
      fail_msg("bus %.9g W: regula falsi %.12g W, GSL Brent %.12g W", g.target, hand, root);
  }
  series_destroy(s);
  free(v);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_memo_matches_reference),
      cmocka_unit_test(test_falsi_vs_gsl),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
