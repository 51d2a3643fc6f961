/* Forward engine: Example 1's closed form, forward against backward on UDDS,
 * the PMSM current loop and its limits, one pedal at a time, trace misses,
 * the audit, every error return. */
#include "core/testutil.h"

#include <stdlib.h>
#include <string.h>

#include "hevsim/forward.h"

static hev_vehicle_params *load(const char *name) {
  hev_vehicle_params *v = malloc(sizeof *v);
  hev_err e;
  if (hev_vehicle_builtin(name, v, &e)) fail_msg("%s", e.msg);
  return v;
}

static hev_cycle *cycle(const char *name) {
  hev_cycle *c;
  hev_err e;
  if (hev_cycle_builtin(name, &c, &e)) fail_msg("%s", e.msg);
  return c;
}

/* A cycle from (time, km/h) pairs. */
static hev_cycle *cycle_kmh(int n, const double *t, const double *kmh) {
  double *v = malloc((size_t)n * sizeof *v);
  for (int i = 0; i < n; i++) v[i] = kmh[i] / 3.6;
  hev_cycle *c;
  hev_err e;
  if (hev_cycle_from_arrays("test", n, t, v, NULL, &c, &e)) fail_msg("%s", e.msg);
  free(v);
  return c;
}

static hev_forward *make(const hev_vehicle_params *v, const hev_forward_options *o) {
  hev_forward *f;
  hev_err e;
  if (hev_forward_new(v, o, &f, &e)) fail_msg("%s", e.msg);
  return f;
}

static void check_audit(const hev_summary *s) {
  const hev_audit *a = &s->audit;
  double sinks = a->aero_J + a->rolling_J + a->grade_J + a->kinetic_J;
  for (int i = 0; i < HEV_LOSS_N; i++) sinks += a->loss_J[i];
  HEV_CHECK_ABS(a->residual_J, a->fuel_J + a->battery_J + a->store_J - sinks, 1e-9 * a->traction_J);
  assert_true(fabs(a->residual_J) < 1e-6 * a->traction_J);
}

/* Lecture Example 1: F_T = 500 N held on a level road from rest (no driver)
 * follows V(t) = V_T tanh(sqrt(K1 K2) t), s(t) = ln cosh(sqrt(K1 K2) t) / K2. */
static void test_example1_closed_form(void **st) {
  (void)st;
  hev_vehicle_params *v = load("example1-ev");
  hev_forward_options o = hev_forward_options_default();
  o.const_force = 1;
  o.const_force_N = 500.0;
  hev_forward *f = make(v, &o);
  double t[] = {0, 7.3, 23.9, 50.01, 97.7, 152.43}, z[6] = {0};
  hev_cycle *c = cycle_kmh(6, t, z);
  hev_ctf_params cp = {.m_kg = 692, .F_T_N = 500, .C0 = 0.009, .C1_s2pm2 = 1.75e-6,
                       .rho_kgpm3 = 1.18, .Cd = 0.2, .A_m2 = 2.0, .g_mps2 = 9.81};
  hev_ctf ctf;
  assert_int_equal(hev_ctf_init(&ctf, &cp, NULL), HEV_OK);
  assert_int_equal(hev_forward_init(f, c), HEV_OK);
  for (int k = 1; k < 6; k++) {
    assert_int_equal(hev_forward_step(f), HEV_OK);
    hev_forward_state s;
    hev_forward_get_state(f, &s);
    HEV_CHECK_REL(s.t_s, t[k], 1e-15);
    /* the closed-form motion (rkf45 at rtol 1e-9 held 1e-6) */
    HEV_CHECK_REL(s.v_mps, hev_ctf_speed_mps(&ctf, t[k]), 1e-13);
    HEV_CHECK_REL(s.x_m, hev_ctf_distance_m(&ctf, t[k]), 1e-12);
    HEV_CHECK_REL(s.traction_N, 500.0, 1e-9); /* the work-equivalent force is F_T */
  }
  /* 0.98 V_T at 152.43 s (DESIGN.md: V_T = 42.079 m/s). */
  HEV_CHECK_REL(ctf.v_terminal_mps, 42.079, 1e-4);
  assert_int_equal(hev_forward_step(f), HEV_DONE);
  hev_summary s;
  hev_forward_summary(f, &s);
  check_audit(&s);
  HEV_CHECK_REL(s.audit.traction_J, 500.0 * hev_ctf_distance_m(&ctf, 152.43), 1e-12);
  hev_forward_free(f);
  hev_cycle_free(c);
  free(v);
}

/* Forward and backward on UDDS: energy within 1 %, the driver tracking to
 * 0.01 km/h, the audit closed, accelerator and brake never together. */
static void forward_vs_backward(const char *name) {
  hev_vehicle_params *v = load(name);
  hev_cycle *c = cycle("udds");
  hev_sim *b;
  hev_summary sb, sf;
  assert_int_equal(hev_sim_new(v, NULL, &b, NULL), HEV_OK);
  assert_int_equal(hev_sim_run(b, c, &sb), HEV_OK);
  hev_forward_options o = hev_forward_options_default();
  o.sim.history = 1;
  hev_forward *f = make(v, &o);
  assert_int_equal(hev_forward_run(f, c, &sf), HEV_OK);
  double eb = sb.audit.fuel_J + sb.audit.battery_J, ef = sf.audit.fuel_J + sf.audit.battery_J;
  HEV_CHECK_REL(ef, eb, 0.01);
  HEV_CHECK_REL(sf.distance_m, sb.distance_m, 1e-3);
  assert_true(sf.miss_max_mps < 0.01 / 3.6);
  assert_int_equal(sf.miss_steps, 0);
  assert_int_equal(sf.steps, c->n - 1);
  check_audit(&sf);
  hev_forward_state s;
  hev_forward_get_state(f, &s);
  assert_int_equal(s.accel_and_brake, 0);
  const double *u = hev_forward_history_extra(f, HEV_F_PEDAL);
  assert_int_equal(hev_forward_history(f)->n, c->n - 1);
  for (int i = 0; i < hev_forward_history(f)->n; i++) assert_true(u[i] >= -1 && u[i] <= 1);
  hev_forward_free(f);
  hev_sim_free(b);
  hev_cycle_free(c);
  free(v);
}

/* The closed-form motion (closed_form = 1, the default) against GSL's rkf45
 * at rtol 1e-9 (closed_form = 0) on UDDS: the same run to the ODE's
 * tolerance (measured 1e-10 .. 3e-10 on energies, 1e-12 on distance), the
 * same step counts, and the audit closed to rounding (the ODE's residual
 * was ~1e-11 of the traction work, the closed form's ~1e-15). */
static void closed_vs_ode(const char *name, const char *cyc) {
  hev_vehicle_params *v = load(name);
  hev_cycle *c = cycle(cyc);
  hev_forward_options o = hev_forward_options_default();
  hev_summary sc, so;
  hev_forward_state st;
  hev_forward *f = make(v, &o);
  assert_int_equal(hev_forward_run(f, c, &sc), HEV_OK);
  hev_forward_get_state(f, &st);
  assert_true(st.ode_steps == (double)(c->n - 1)); /* one solve per step */
  hev_forward_free(f);
  o.closed_form = 0;
  f = make(v, &o);
  assert_int_equal(hev_forward_run(f, c, &so), HEV_OK);
  hev_forward_free(f);
  double ec = sc.audit.fuel_J + sc.audit.battery_J, eo = so.audit.fuel_J + so.audit.battery_J;
  HEV_CHECK_REL(ec, eo, 1e-8);
  HEV_CHECK_REL(sc.audit.aero_J, so.audit.aero_J, 1e-8);
  HEV_CHECK_REL(sc.audit.rolling_J, so.audit.rolling_J, 1e-8);
  HEV_CHECK_REL(sc.distance_m, so.distance_m, 1e-9);
  HEV_CHECK_REL(sc.miss_rms_mps, so.miss_rms_mps, 1e-6);
  assert_int_equal(sc.clipped_steps, so.clipped_steps);
  assert_int_equal(sc.miss_steps, so.miss_steps);
  assert_true(fabs(sc.audit.residual_J) < 1e-13 * sc.audit.traction_J);
  hev_cycle_free(c);
  free(v);
}

static void test_closed_form(void **st) {
  (void)st;
  closed_vs_ode("midsize-bev", "udds");
  closed_vs_ode("midsize-sedan", "udds");
  closed_vs_ode("midsize-bev", "us06");
}

static void test_udds_bev(void **st) { (void)st; forward_vs_backward("midsize-bev"); }
static void test_udds_sedan(void **st) { (void)st; forward_vs_backward("midsize-sedan"); }

/* The current loop with Kp = L w_c, Ki = R w_c and decoupling is the first
 * order w_c / (s + w_c). Standing (all currents and integrators 0) until the
 * reference speed steps up at 2 s: full pedal, i_q reference at the current
 * limit, i_q(2 + t) = I_ref (1 - exp(-w_c t)) while the voltage stays inside
 * its limit (w_c = 500 rad/s: Kp I_ref = 57 V < 173 V). */
static void test_current_loop_step(void **st) {
  (void)st;
  hev_vehicle_params *v = load("erickshaw");
  hev_forward_options o = hev_forward_options_default();
  o.current_bandwidth_radps = 500.0;
  hev_forward *f = make(v, &o);
  enum { N = 260 };
  double t[N], kmh[N];
  for (int i = 0; i < 200; i++) t[i] = 0.01 * i, kmh[i] = 0.0;
  for (int i = 200; i < N; i++) t[i] = 1.99 + 1e-4 * (i - 199), kmh[i] = 20.0;
  hev_cycle *c = cycle_kmh(N, t, kmh);
  assert_int_equal(hev_forward_init(f, c), HEV_OK);
  hev_forward_state s;
  for (int k = 1; k < 200; k++) assert_int_equal(hev_forward_step(f), HEV_OK);
  hev_forward_get_state(f, &s);
  HEV_CHECK_REL(s.t_s, 1.99, 1e-12);
  HEV_CHECK_ABS(s.iq_A, 0.0, 0.0);
  double iref = 12.0 / (1.5 * 3 * 0.26603), wc = 500.0; /* 12 N m at id = 0 (Table 2) */
  for (int k = 200; k < N; k++) {
    assert_int_equal(hev_forward_step(f), HEV_OK);
    hev_forward_get_state(f, &s);
    HEV_CHECK_REL(s.iq_ref_A, iref, 1e-4);
    HEV_CHECK_REL(s.iq_A, iref * (1 - exp(-wc * (s.t_s - 1.99))), 1e-6);
  }
  /* At 1.996 s, three time constants 3/w_c: 95.0 % of the way. */
  HEV_CHECK_REL(s.t_s, 1.996, 1e-12);
  HEV_CHECK_REL(s.iq_A / s.iq_ref_A, 1 - exp(-3.0), 1e-6);
  hev_forward_free(f);
  hev_cycle_free(c);
  free(v);
}

/* Above base speed at full pedal: the torque is the envelope of both limits
 * (hev_pmsm_torque_max_Nm at the step's bus voltage), below the current-
 * limited 12 N m, with field weakening (i_d < 0), |i| <= I_max. */
static void test_torque_above_base_speed(void **st) {
  (void)st;
  hev_vehicle_params *v = load("erickshaw");
  hev_forward *f = make(v, NULL);
  double vdc = 83 * 3.6; /* near the OCV: base speed of the table's motor */
  double wb = hev_pmsm_base_speed_radps(&v->pmsm, vdc);
  double kmh0 = wb * 1.12 / 6 * 0.2736 * 3.6; /* 12 % above base speed */
  enum { N = 40 };
  double t[N], kmh[N];
  for (int i = 0; i < N; i++) t[i] = 1e-3 * i, kmh[i] = i ? kmh0 + 10 : kmh0;
  hev_cycle *c = cycle_kmh(N, t, kmh);
  assert_int_equal(hev_forward_init(f, c), HEV_OK);
  hev_forward_state s;
  for (int k = 1; k < N; k++) assert_int_equal(hev_forward_step(f), HEV_OK);
  hev_forward_get_state(f, &s);
  assert_true(s.w_m_radps > 1.1 * wb);
  /* the references are planned with the default 5 % voltage reserve */
  double idm, iqm, vbus = s.vmax_V / v->pmsm.voltage_factor * (1 - 0.05);
  double tmax = hev_pmsm_torque_max_Nm(&v->pmsm, s.w_m_radps, vbus, 1, &idm, &iqm);
  assert_true(tmax < 12.0 * 0.98);
  HEV_CHECK_REL(s.torque_Nm, tmax, 2e-3);
  assert_true(s.id_A < -0.1);
  assert_true(hypot(s.id_A, s.iq_A) <= v->pmsm.current_max_A * (1 + 1e-6));
  hev_forward_free(f);
  hev_cycle_free(c);
  free(v);
}

/* IM240 and US06 are beyond 3.77 kW: reported as tracking error; the runs
 * finish with the audit closed and one pedal at a time. */
static void test_trace_miss(void **st) {
  (void)st;
  const char *cycles[] = {"im240", "us06"};
  hev_vehicle_params *v = load("erickshaw");
  for (int i = 0; i < 2; i++) {
    hev_cycle *c = cycle(cycles[i]);
    hev_forward *f = make(v, NULL);
    hev_summary s;
    assert_int_equal(hev_forward_run(f, c, &s), HEV_OK);
    assert_int_equal(s.steps, c->n - 1);
    assert_true(s.miss_max_mps > 20 / 3.6);
    assert_true(s.miss_steps > 10);
    assert_true(s.distance_m < 0.9 * s.cycle_distance_m);
    check_audit(&s);
    hev_forward_state fs;
    hev_forward_get_state(f, &fs);
    assert_int_equal(fs.accel_and_brake, 0);
    hev_forward_free(f);
    hev_cycle_free(c);
  }
  free(v);
}

/* Without PMSM dynamics (pmsm = 0) the erickshaw uses its motor map. */
static void test_pmsm_off(void **st) {
  (void)st;
  hev_vehicle_params *v = load("erickshaw");
  hev_forward_options o = hev_forward_options_default();
  o.pmsm = 0;
  hev_forward *f = make(v, &o);
  assert_int_equal(hev_forward_uses_pmsm(f), 0);
  hev_cycle *c = cycle("im240");
  hev_summary s;
  assert_int_equal(hev_forward_run(f, c, &s), HEV_OK);
  check_audit(&s);
  hev_forward_free(f);
  hev_cycle_free(c);
  free(v);
}

static void test_errors(void **st) {
  (void)st;
  hev_vehicle_params *v = load("midsize-bev");
  hev_forward *f;
  hev_err e;
  hev_forward_options o = hev_forward_options_default();
  o.rtol = 0;
  HEV_CHECK_RC(hev_forward_new(v, &o, &f, &e), HEV_EINVAL);
  assert_null(f);
  o = hev_forward_options_default(), o.brake_mu = 5;
  HEV_CHECK_RC(hev_forward_new(v, &o, &f, &e), HEV_EINVAL);
  o = hev_forward_options_default(), o.const_force = 1, o.const_force_N = 0;
  HEV_CHECK_RC(hev_forward_new(v, &o, &f, &e), HEV_EINVAL);
  o = hev_forward_options_default(), o.pmsm = 3;
  HEV_CHECK_RC(hev_forward_new(v, &o, &f, &e), HEV_EINVAL);
  o = hev_forward_options_default(), o.current_bandwidth_radps = -1;
  HEV_CHECK_RC(hev_forward_new(v, &o, &f, &e), HEV_EINVAL);
  o = hev_forward_options_default(), o.voltage_margin = 0.5;
  HEV_CHECK_RC(hev_forward_new(v, &o, &f, &e), HEV_EINVAL);
  o = hev_forward_options_default(), o.driver.kff = 2;
  HEV_CHECK_RC(hev_forward_new(v, &o, &f, &e), HEV_EINVAL);
  assert_non_null(strstr(e.msg, "driver.kff"));
  hev_vehicle_params *sedan = load("midsize-sedan");
  o = hev_forward_options_default(), o.pmsm = 1;
  HEV_CHECK_RC(hev_forward_new(sedan, &o, &f, &e), HEV_EUNSUP);
  sedan->info.architecture = HEV_ARCH_N + 3; /* no powertrain registered */
  HEV_CHECK_RC(hev_forward_new(sedan, NULL, &f, &e), HEV_EUNSUP);
  v->body.mass_kg = -1;
  assert_int_not_equal(hev_forward_new(v, NULL, &f, &e), HEV_OK);
  v->body.mass_kg = 1600;
  f = make(v, NULL);
  HEV_CHECK_RC(hev_forward_step(f), HEV_EINVAL);
  HEV_CHECK_RC(hev_forward_init(f, NULL), HEV_EINVAL);
  hev_cycle *c;
  if (hev_cycle_from_arrays("x", 2, (double[]){0, 1}, (double[]){0, 0}, NULL, &c, &e))
    fail_msg("%s", e.msg);
  c->n = 1;
  HEV_CHECK_RC(hev_forward_init(f, c), HEV_EINVAL);
  c->n = 2;
  hev_cycle_free(c);
  hev_forward_free(f);
  hev_forward_free(NULL);
  assert_null(hev_forward_column(-1));
  assert_string_equal(hev_forward_column(HEV_F_IQ)->name, "iq_A");
  free(sedan);
  free(v);
}


/* One forward run of v with the PMSM current loop `loop` (PMSM in use):
 * its summary and its end state. */
static void run_loop(hev_vehicle_params *v, const hev_cycle *c, const hev_forward_options *o,
                     int loop, hev_summary *s, hev_forward_state *st) {
  v->pmsm.current_loop = loop;
  hev_forward *f = make(v, o);
  assert_int_equal(hev_forward_uses_pmsm(f), 1);
  assert_int_equal(hev_forward_run(f, c, s), HEV_OK);
  hev_forward_get_state(f, st);
  hev_forward_free(f);
}

/* v's current loop is refused with tyre slip, the message naming it. */
static void refused_with_slip(const hev_vehicle_params *v, hev_forward_options o,
                              const char *named) {
  hev_forward *f;
  hev_err e;
  o.slip = 1;
  HEV_CHECK_RC(hev_forward_new(v, &o, &f, &e), HEV_EINVAL);
  assert_non_null(strstr(e.msg, named));
}

/* pmsm.current_loop averaged (the PI loop's steady state at every instant)
 * against the dynamic loop on the erickshaw: the dynamic currents lag each
 * step's new reference by 1/w_c = 0.5 ms, 0.05 % of a 1 s step, so battery
 * energy and distance agree within 0.1 % (measured 0.025 % / 0.0025 % on
 * IM240, 0.047 % / 0.014 % on UDDS), the tracking error's rms within 0.05 %;
 * the averaged run's audit closes and it takes under 1 % of the ODE steps. */
static void averaged_vs_dynamic(const char *cyc) {
  hev_vehicle_params *v = load("erickshaw");
  hev_cycle *c = cycle(cyc);
  hev_forward_options o = hev_forward_options_default();
  o.sim.history = 0;
  hev_summary sd, sa;
  hev_forward_state std, st;
  run_loop(v, c, &o, HEV_PMSM_LOOP_DYNAMIC, &sd, &std);
  run_loop(v, c, &o, HEV_PMSM_LOOP_AVERAGED, &sa, &st);
  check_audit(&sa);
  HEV_CHECK_REL(sa.audit.battery_J, sd.audit.battery_J, 1e-3);
  HEV_CHECK_REL(sa.distance_m, sd.distance_m, 1e-3);
  HEV_CHECK_REL(sa.miss_rms_mps, sd.miss_rms_mps, 5e-4);
  assert_true(st.ode_steps < 0.01 * std.ode_steps);
  /* the end-of-run currents are the loop's steady state at the end speed */
  double id, iq;
  hev_pmsm_current_ss(&v->pmsm, st.id_ref_A, st.iq_ref_A, st.w_m_radps, st.vmax_V, &id, &iq);
  HEV_CHECK_ABS(st.id_A, id, 0);
  HEV_CHECK_ABS(st.iq_A, iq, 0);
  refused_with_slip(v, o, "pmsm.current_loop");
  hev_cycle_free(c);
  free(v);
}

static void test_averaged_im240(void **st) { (void)st; averaged_vs_dynamic("im240"); }
static void test_averaged_udds(void **st) { (void)st; averaged_vs_dynamic("udds"); }

/* pmsm.current_loop analytic (the dynamic loop's currents in closed form
 * while the PI stays within its voltage limit, the ODE's where it does not,
 * there by Cash-Karp) against the dynamic loop integrated as ODE states
 * (rkf45): the same model, so the two differ by the solvers' own errors
 * (tolerance 1e-9 relative per step): battery energy, distance and the
 * tracking error's rms within 1e-8 relative (measured 1.3e-10 / 3.8e-11 /
 * 4.4e-10 on IM240, 6.6e-10 / 9.3e-11 / 5.2e-10 on UDDS, 8.3e-10 / 2.8e-10
 * / 2.0e-10 on US06; with rkf45 in the saturated stretches too 1.3e-10 /
 * 5.9e-11 / 4.5e-10, 6.5e-10 / 9.4e-11 / 5.4e-10, 8.4e-10 / 2.9e-10 /
 * 2.0e-10), every
 * loss bin within 1e-7 (the brakes' 2e-8 on UDDS and US06), the end
 * currents within 1e-6 A; the audit closes; the saturated stretches are
 * taken (IM240's full-pedal climbs) and the run takes under 10 % of the
 * dynamic run's ODE steps. */
static void analytic_vs_dynamic(const char *cyc) {
  hev_vehicle_params *v = load("erickshaw");
  hev_cycle *c = cycle(cyc);
  hev_forward_options o = hev_forward_options_default();
  o.sim.history = 0;
  hev_summary sd, sa;
  hev_forward_state std, sta;
  run_loop(v, c, &o, HEV_PMSM_LOOP_DYNAMIC, &sd, &std);
  assert_int_equal(std.pmsm_saturated_segments, 0);
  run_loop(v, c, &o, HEV_PMSM_LOOP_ANALYTIC, &sa, &sta);
  check_audit(&sa);
  HEV_CHECK_REL(sa.audit.battery_J, sd.audit.battery_J, 1e-8);
  HEV_CHECK_REL(sa.distance_m, sd.distance_m, 1e-8);
  HEV_CHECK_REL(sa.miss_rms_mps, sd.miss_rms_mps, 1e-8);
  for (int i = 0; i < HEV_LOSS_N; i++)
    HEV_CHECK_ABS(sa.audit.loss_J[i], sd.audit.loss_J[i], 1e-7 * fabs(sd.audit.loss_J[i]) + 1e-9);
  HEV_CHECK_ABS(sta.id_A, std.id_A, 1e-6);
  HEV_CHECK_ABS(sta.iq_A, std.iq_A, 1e-6);
  assert_true(sta.pmsm_saturated_segments > 0);
  assert_true(sta.ode_steps < 0.1 * std.ode_steps);
  refused_with_slip(v, o, "pmsm.current_loop analytic");
  hev_cycle_free(c);
  free(v);
}

static void test_analytic_im240(void **st) { (void)st; analytic_vs_dynamic("im240"); }
static void test_analytic_udds(void **st) { (void)st; analytic_vs_dynamic("udds"); }
static void test_analytic_us06(void **st) { (void)st; analytic_vs_dynamic("us06"); }

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_example1_closed_form), cmocka_unit_test(test_udds_bev),
      cmocka_unit_test(test_udds_sedan),           cmocka_unit_test(test_current_loop_step),
      cmocka_unit_test(test_torque_above_base_speed), cmocka_unit_test(test_trace_miss),
      cmocka_unit_test(test_pmsm_off),             cmocka_unit_test(test_errors),
      cmocka_unit_test(test_averaged_im240),       cmocka_unit_test(test_averaged_udds),
      cmocka_unit_test(test_closed_form),          cmocka_unit_test(test_analytic_im240),
      cmocka_unit_test(test_analytic_udds),        cmocka_unit_test(test_analytic_us06),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
