/* hev_sim_run's kept record (issue 16): a BEV or conventional run without
 * history steps through ops->step_kept (no clear of the step record, only
 * the fields the powertrain writes booked) and falls back to hev_sim_step
 * for the steps it does not take. (1) Every BEV built-in on every built-in
 * cycle, from its SOC and from a nearly empty pack (the car falls off the
 * trace), with the adhesion cap and without, and on ice; the sedan as built,
 * with a torque converter, and at 4 t (off the trace): the summary with
 * history (every step hev_sim_step's) and without are the same bit for bit.
 * (2) The contract of HEV_KEPT_ELECTRIC / _ENGINE: on a record filled with a
 * byte pattern, step_kept writes exactly the kept fields, with the values of
 * the cleared step, and a HEV_ELIMIT leaves the record untouched. */
#include "core/testutil.h"

#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "hevsim/cycle.h"
#include "hevsim/sim.h"

#define hev_pt_bev test_pt_bev
#include "powertrain/bev.c"
#undef hev_pt_bev
#define hev_pt_conventional test_pt_conventional
#include "powertrain/conventional.c"
#undef hev_pt_conventional

static const char *const bevs[] = {"midsize-bev", "example1-ev", "erickshaw"};
#define N_BEVS (int)(sizeof bevs / sizeof *bevs)

static hev_vehicle_params *load(const char *name, const char *set) {
  hev_vehicle_params *v = malloc(sizeof *v);
  hev_err e;
  if (hev_vehicle_builtin(name, v, &e)) fail_msg("%s", e.msg);
  if (set && hev_vehicle_apply(v, set, &e)) fail_msg("%s: %s", set, e.msg);
  return v;
}

/* The summary of v on cycle c with options o, history on or off. */
static void run_one(const hev_vehicle_params *v, hev_sim_options o, int history, double soc,
                    const hev_cycle *c, hev_summary *out) {
  hev_sim *s;
  o.history = history;
  o.soc_initial = soc;
  HEV_CHECK_RC(hev_sim_new(v, &o, &s, NULL), HEV_OK);
  memset(out, 0, sizeof *out);
  int rc = hev_sim_run(s, c, out);
  if (rc != HEV_OK) fail_msg("%s on %s: %s", v->info.name, c->name, hev_sim_errmsg(s));
  hev_sim_free(s);
}

/* Returns the number of clipped steps (so the caller knows a variant
 * reached the fallback). */
static int runs_alike(const hev_vehicle_params *v, hev_sim_options o, double soc, const char *cyc) {
  hev_cycle *c;
  HEV_CHECK_RC(hev_cycle_builtin(cyc, &c, NULL), HEV_OK);
  hev_summary a, b;
  run_one(v, o, 1, soc, c, &a);
  run_one(v, o, 0, soc, c, &b);
  if (memcmp(&a, &b, sizeof a))
    fail_msg("%s on %s (soc %g, adhesion %d): kept run differs: battery %.17g / %.17g J, "
             "brakes %.17g / %.17g J, soc %.17g / %.17g, clipped %d / %d",
             v->info.name, cyc, soc, o.adhesion_limit, a.audit.battery_J, b.audit.battery_J,
             a.audit.loss_J[HEV_LOSS_BRAKES], b.audit.loss_J[HEV_LOSS_BRAKES], a.soc_final,
             b.soc_final, a.clipped_steps, b.clipped_steps);
  hev_cycle_free(c);
  return a.clipped_steps + a.adhesion_steps;
}

static void test_summaries_alike(void **state) {
  (void)state;
  int fallbacks = 0;
  for (int i = 0; i < N_BEVS; i++) {
    hev_vehicle_params *v = load(bevs[i], NULL);
    hev_sim_options o = hev_sim_options_default();
    for (int k = 0; k < hev_cycle_builtin_count(); k++) {
      const char *cyc = hev_cycle_builtin_name(k);
      runs_alike(v, o, NAN, cyc);
      fallbacks += runs_alike(v, o, v->battery.soc_min + 0.013, cyc);
      o.adhesion_limit = 0;
      runs_alike(v, o, NAN, cyc);
      o.adhesion_limit = 1;
    }
    free(v);
    v = load(bevs[i], "body.surface=ice");
    hev_sim_options o2 = hev_sim_options_default();
    fallbacks += runs_alike(v, o2, NAN, "us06");
    o2.adhesion_limit = 0;
    fallbacks += runs_alike(v, o2, NAN, "us06");
    free(v);
  }
  assert_true(fallbacks > 100); /* the fallback was exercised */
  const char *const sedans[] = {NULL, "gearbox.torque_converter=true", "body.mass_kg=4000"};
  fallbacks = 0;
  for (int i = 0; i < 3; i++) {
    hev_vehicle_params *v = load("midsize-sedan", sedans[i]);
    hev_sim_options o = hev_sim_options_default();
    for (int k = 0; k < hev_cycle_builtin_count(); k++)
      fallbacks += runs_alike(v, o, NAN, hev_cycle_builtin_name(k));
    free(v);
  }
  assert_true(fallbacks > 10);
}

/* The HEV_KEPT_ENGINE fields of *from copied into *to. */
static void copy_kept_engine(hev_pt_step *to, const hev_pt_step *from) {
  to->wheel_force_N = from->wheel_force_N;
  to->brake_force_N = from->brake_force_N;
  to->fuel_kg = from->fuel_kg;
  to->fuel_J = from->fuel_J;
  to->loss_J[HEV_LOSS_BRAKES] = from->loss_J[HEV_LOSS_BRAKES];
  for (int i = HEV_LOSS_GEARBOX; i <= HEV_LOSS_AUX; i++) to->loss_J[i] = from->loss_J[i];
  to->engine_omega_radps = from->engine_omega_radps;
  to->engine_torque_Nm = from->engine_torque_Nm;
  to->gear = from->gear;
  to->engine_on = from->engine_on;
  to->engine_start = from->engine_start;
  to->clipped = from->clipped;
  to->mode = from->mode;
}

/* The HEV_KEPT_ELECTRIC fields of *from copied into *to. */
static void copy_kept(hev_pt_step *to, const hev_pt_step *from) {
  to->wheel_force_N = from->wheel_force_N;
  to->brake_force_N = from->brake_force_N;
  to->batt_chem_J = from->batt_chem_J;
  for (int i = HEV_LOSS_BRAKES; i <= HEV_LOSS_GEARBOX; i++) to->loss_J[i] = from->loss_J[i];
  to->loss_J[HEV_LOSS_AUX] = from->loss_J[HEV_LOSS_AUX];
  to->soc = from->soc;
  to->batt_current_A = from->batt_current_A;
  to->batt_power_W = from->batt_power_W;
  to->bus_V = from->bus_V;
  to->motor_omega_radps = from->motor_omega_radps;
  to->motor_torque_Nm = from->motor_torque_Nm;
  to->gear = from->gear;
  to->clipped = from->clipped;
  to->mode = from->mode;
}

typedef struct kept_pt {
  int (*create)(const hev_vehicle_params *, void **, hev_err *);
  void (*destroy)(void *);
  void (*reset)(void *, double);
  int (*step)(void *, const hev_demand *, hev_pt_step *);
  int (*step_kept)(void *, const hev_demand *, hev_pt_step *);
  int (*kept)(const void *);
  void (*copy)(hev_pt_step *, const hev_pt_step *);
  int kind;
} kept_pt;

static const kept_pt bev_pt = {bev_create, bev_destroy, bev_reset, bev_step,
                               bev_step_kept, bev_kept, copy_kept, HEV_KEPT_ELECTRIC};
static const kept_pt conv_pt = {conv_create, conv_destroy, conv_reset, conv_step,
                                conv_step_kept, conv_kept, copy_kept_engine, HEV_KEPT_ENGINE};

/* Two handles of v stepped through cycle `name` from soc: one by step, one
 * by step_kept into a patterned record. Returns the ELIMIT count. */
static int kept_fields(const kept_pt *pt, const hev_vehicle_params *v, const char *name,
                       double soc) {
  hev_cycle *c;
  hev_road road;
  void *p, *q;
  HEV_CHECK_RC(hev_cycle_builtin(name, &c, NULL), HEV_OK);
  HEV_CHECK_RC(hev_vehicle_road_init(&road, v, NULL), HEV_OK);
  HEV_CHECK_RC(pt->create(v, &p, NULL), HEV_OK);
  HEV_CHECK_RC(pt->create(v, &q, NULL), HEV_OK);
  assert_int_equal(pt->kept(p), pt->kind);
  pt->reset(p, soc);
  pt->reset(q, soc);
  int limits = 0;
  for (int k = 1; k < c->n; k++) {
    hev_demand d = {0};
    double dt = c->time_s[k] - c->time_s[k - 1], grade = 0.5 * (c->grade[k - 1] + c->grade[k]);
    hev_demand_set(&d, &road, v->body.wheel_radius_m, c->speed_mps[k - 1], c->speed_mps[k], dt,
                   grade, NULL);
    hev_pt_step a, b, want;
    memset(&b, 0xa5, sizeof b);
    memset(&want, 0xa5, sizeof want);
    int ra = pt->step(p, &d, &a), rb = pt->step_kept(q, &d, &b);
    assert_int_equal(ra, rb);
    if (ra == HEV_ELIMIT) {
      if (memcmp(&b, &want, sizeof b)) fail_msg("%s on %s step %d: HEV_ELIMIT wrote", v->info.name, name, k);
      limits++;
      d.clip = 1;
      ra = pt->step(p, &d, &a), rb = pt->step_kept(q, &d, &b);
      assert_int_equal(ra, rb);
    }
    assert_int_equal(ra, HEV_OK);
    pt->copy(&want, &a);
    if (memcmp(&b, &want, sizeof b))
      fail_msg("%s on %s step %d: the kept record is not the kept fields of the step", v->info.name,
               name, k);
  }
  pt->destroy(p);
  pt->destroy(q);
  hev_cycle_free(c);
  return limits;
}

static void test_kept_fields(void **state) {
  (void)state;
  int limits = 0;
  for (int i = 0; i < N_BEVS; i++) {
    hev_vehicle_params *v = load(bevs[i], NULL);
    kept_fields(&bev_pt, v, "udds", v->battery.soc_init);
    limits += kept_fields(&bev_pt, v, "us06", v->battery.soc_min + 0.013);
    free(v);
  }
  assert_true(limits > 10);
  limits = 0;
  const char *const sedans[] = {NULL, "gearbox.torque_converter=true", "body.mass_kg=4000"};
  for (int i = 0; i < 3; i++) {
    hev_vehicle_params *v = load("midsize-sedan", sedans[i]);
    kept_fields(&conv_pt, v, "udds", NAN);
    limits += kept_fields(&conv_pt, v, "us06", NAN);
    free(v);
  }
  assert_true(limits > 10);
}

/* No kept step where a record's fields vary or a CVT's control runs
 * before a HEV_ELIMIT: a BEV with a CVT, the sedan with a CVT or with
 * stop-start. */
static void not_kept(const kept_pt *pt, const char *name, const char *set) {
  hev_vehicle_params *v = load(name, set);
  void *p;
  HEV_CHECK_RC(pt->create(v, &p, NULL), HEV_OK);
  assert_int_equal(pt->kept(p), HEV_KEPT_NONE);
  pt->destroy(p);
  free(v);
}

static void test_not_kept(void **state) {
  (void)state;
  not_kept(&bev_pt, "midsize-bev", "gearbox.type=cvt");
  not_kept(&conv_pt, "midsize-sedan", "gearbox.type=cvt");
  not_kept(&conv_pt, "midsize-sedan", "control.stop_start=true");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_summaries_alike),
      cmocka_unit_test(test_kept_fields),
      cmocka_unit_test(test_not_kept),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
