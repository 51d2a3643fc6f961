/* The procedures: thermal model off gives today's hot runs to round-off, the
 * audit closes in every phase with the thermal bins, the soak between bags
 * is the exponential, the composite on a measured test's bags, bad input. */
#include "core/testutil.h"
#include "hevsim/battery.h"
#include "hevsim/engine.h"
#include "hevsim/procedure.h"
#include "hevsim/sim.h"
#include "hevsim/units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static hev_vehicle_params *load(const char *name) {
  hev_vehicle_params *v = malloc(sizeof *v);
  hev_err e;
  if (hev_vehicle_builtin(name, v, &e)) fail_msg("%s", e.msg);
  return v;
}

static void hot_run(const hev_vehicle_params *v, const char *cycle, hev_summary *m) {
  hev_sim *s;
  hev_cycle *c;
  hev_err e;
  if (hev_sim_new(v, NULL, &s, &e)) fail_msg("%s", e.msg);
  HEV_CHECK_RC(hev_cycle_builtin(cycle, &c, NULL), HEV_OK);
  HEV_CHECK_RC(hev_sim_run(s, c, m), HEV_OK);
  hev_cycle_free(c);
  hev_sim_free(s);
}

/* Thermal off: bags 1 + 2 are one hot UDDS run, the HWFET test run a hot
 * HWFET run (a conventional car has no state across the prep but the engine's
 * temperature); fuel equal to round-off. */
static void test_thermal_off_is_hot_run(void **state) {
  (void)state;
  hev_vehicle_params *v = load("midsize-sedan");
  hev_proc_result *r = malloc(sizeof *r);
  hev_proc_options o = hev_proc_options_default();
  o.thermal = 0;
  hev_err e;
  if (hev_procedure_run(v, HEV_PROC_FTP75, &o, r, &e)) fail_msg("%s", e.msg);
  hev_summary m;
  hot_run(v, "udds", &m);
  HEV_CHECK_REL(r->phase[0].sum.fuel_kg + r->phase[1].sum.fuel_kg, m.fuel_kg, 1e-12);
  HEV_CHECK_REL(r->phase[0].sum.distance_m + r->phase[1].sum.distance_m, m.distance_m, 1e-12);
  HEV_CHECK_REL(r->cold_mpg, m.fuel_economy_mpg, 1e-12);
  HEV_CHECK_REL(r->phase[0].friction_fuel_J + r->phase[0].catalyst_fuel_J, 0, 0);
  if (hev_procedure_run(v, HEV_PROC_HWFET, &o, r, &e)) fail_msg("%s", e.msg);
  hot_run(v, "hwfet", &m);
  HEV_CHECK_REL(r->result_mpg, m.fuel_economy_mpg, 1e-12);
  free(r);
  free(v);
}

/* Every procedure on every built-in vehicle: each phase's audit closes with
 * the thermal bins (|residual| < 1e-6 of the traction energy); a procedure
 * that does not apply is refused with a message (HEV_EINVAL: a fuel-cell car
 * everywhere, a range test with an engine, cd-udds without one), and the one
 * vehicle too weak for the multi-cycle test (the e-rickshaw loses the HFET's
 * trace) says so (HEV_ERANGE). */
static int applies(const hev_vehicle_params *v, int p) {
  int batt = v->present[HEV_SEC_BATTERY], eng = v->present[HEV_SEC_ENGINE];
  if (v->info.architecture == HEV_ARCH_FUELCELL) return 0;
  if (p == HEV_PROC_RANGE_UDDS || p == HEV_PROC_RANGE_HWFET || p == HEV_PROC_RANGE_MCT)
    return batt && !eng;
  return p == HEV_PROC_CD_UDDS || p == HEV_PROC_CD_HWFET ? batt && eng && v->battery.plug_in : 1;
}

static void audit_phases(const char *veh, int p, const hev_proc_result *r) {
  for (int k = 0; k < r->nphases; k++) {
    const hev_phase *ph = &r->phase[k];
    if (!(fabs(ph->residual_J) < 1e-6 * ph->sum.audit.traction_J))
      fail_msg("%s %s %s: residual %g J of %g J", veh, hev_procedure_name(p), ph->name,
               ph->residual_J, ph->sum.audit.traction_J);
    if (ph->friction_fuel_J < 0 || ph->catalyst_fuel_J < 0 || ph->climate_J < 0)
      fail_msg("%s %s %s: negative thermal bin", veh, hev_procedure_name(p), ph->name);
  }
}

/* The cold FTP with a PTC heater on an engine vehicle: audit, electricity = heat. */
static void audit_ptc(const char *veh, hev_vehicle_params *v, hev_proc_result *r) {
  v->thermal.ptc_heater_W = 1.37e3;
  hev_err e;
  if (hev_procedure_run(v, HEV_PROC_COLD_FTP, NULL, r, &e)) fail_msg("%s", e.msg);
  double booked = 0, heat = 0;
  for (int k = 0; k < r->nphases; k++) {
    const hev_phase *ph = &r->phase[k];
    if (!(fabs(ph->residual_J) < 1e-6 * ph->sum.audit.traction_J) || ph->ptc_J < 0)
      fail_msg("%s cold-ftp PTC %s: residual %g J of %g J, PTC %g J", veh, ph->name,
               ph->residual_J, ph->sum.audit.traction_J, ph->ptc_J);
    booked += ph->ptc_J, heat += ph->ptc_heat_J;
  }
  if (!(booked > 0 && fabs(booked - heat) <= r->ptc_mismatch_W * 1874.0 + 1e-6) ||
      r->ptc_passes >= 8 || r->cabin_cold)
    fail_msg("%s cold-ftp PTC: booked %g J, heat %g J, %d passes", veh, booked, heat, r->ptc_passes);
}

static void test_audit_closes(void **state) {
  (void)state;
  hev_proc_result *r = malloc(sizeof *r);
  int ran = 0;
  for (int i = 0; i < hev_vehicle_builtin_count(); i++) {
    const char *veh = hev_vehicle_builtin_name(i);
    hev_vehicle_params *v = load(veh);
    /* the charge-depleting tests' audit on every hybrid layout whose
       controller can deplete a full pack, each given a plug (battery.plug_in;
       not series-lecture's max_soc strategy, vehicle.c refuses it) */
    if (v->present[HEV_SEC_ENGINE] && v->present[HEV_SEC_BATTERY] &&
        !(v->info.architecture == HEV_ARCH_SERIES && v->series_control.strategy == HEV_SERIES_MAX_SOC))
      v->battery.plug_in = 1;
    for (int p = 0; p < HEV_PROC_N; p++) {
      hev_err e = {0};
      int rc = hev_procedure_run(v, p, NULL, r, &e);
      int want = !applies(v, p) ? HEV_EINVAL
                 : !strcmp(veh, "erickshaw") && p == HEV_PROC_RANGE_MCT ? HEV_ERANGE : HEV_OK;
      if (rc != want || (rc && !e.msg[0]))
        fail_msg("%s %s: rc %d, expected %d (%s)", veh, hev_procedure_name(p), rc, want, e.msg);
      if (!rc) audit_phases(veh, p, r), ran++;
    }
    if (v->present[HEV_SEC_ENGINE]) audit_ptc(veh, v, r);
    free(v);
  }
  /* 3 BEVs x 8 (less the e-rickshaw's MCT), the conventional car's 5, five
     hybrids with a plug x 7 (cd-udds and cd-hwfet included), series-lecture's
     5, none of the 3 fuel-cell cars' */
  assert_int_equal(ran, 3 * 8 - 1 + 5 + 5 * 7 + 5);
  free(r);
}

/* The 10 min soak between bag 2 and bag 3 is the exponential solution. */
static void test_soak_between_bags(void **state) {
  (void)state;
  hev_vehicle_params *v = load("midsize-sedan");
  hev_proc_result *r = malloc(sizeof *r);
  hev_err e;
  if (hev_procedure_run(v, HEV_PROC_FTP75, NULL, r, &e)) fail_msg("%s", e.msg);
  double amb = 298.15, T2 = r->phase[1].engine_K_end;
  HEV_CHECK_REL(r->phase[2].engine_K_start, amb + (T2 - amb) * exp(-600.0 / (2.4 * 3600)), 1e-12);
  HEV_CHECK_REL(r->phase[0].engine_K_start, amb, 0);
  /* the cold start costs fuel: bag 1 above bag 3 (same trace) */
  assert_true(r->phase[0].sum.fuel_kg > r->phase[2].sum.fuel_kg * 1.05);
  free(r);
  free(v);
}

/* A pack soaked at -7 C (cold FTP) starts cold, its resistance up by the
 * Arrhenius factor, and warms from its own loss; the 10 min key-off soak
 * cools it along the exponential. midsize-bev with battery.thermal on:
 * 287.3 kg x 1000 J/(kg K), hA 7.9 W/K, Ea/R 3716 K, R0 given at 25 C.
 * By hand:
 *   R0(-7 C) / R0(25 C) = exp(3716 (1/266.15 - 1/298.15))
 *                       = exp(3716 x 0.00040326) = exp(1.49852) = 4.4751
 *   tau = 287300 / 7.9 = 36367.09 s; after 600 s: exp(-600/36367.09) = 0.983637
 *   warming from ambient over t with loss Q (C dT/dt = q - hA (T - T_amb),
 *   T >= T_amb): Q/C (1 - t/tau) <= T_end - T_amb <= Q/C. */
static void test_battery_soak(void **state) {
  (void)state;
  hev_vehicle_params *v = load("midsize-bev");
  hev_proc_result *r = malloc(sizeof *r), *w = malloc(sizeof *w);
  hev_err e;
  v->battery.thermal = 1;
  v->battery.thermal_mass_kg = 287.3;
  v->battery.cp_JpkgK = 1000;
  v->battery.ha_WpK = 7.9;
  v->battery.r0_arrhenius_K = 3716;
  v->battery.t_ref_K = 298.15;
  double amb = 266.15, C = 287.3 * 1000;
  /* the resistance at the soak temperature, against 25 C */
  hev_battery *b;
  v->battery.t_init_K = amb;
  if (hev_battery_new(&v->battery, &b, &e)) fail_msg("%s", e.msg);
  double r_cold = hev_battery_r0_ohm(b);
  hev_battery_free(b);
  v->battery.t_init_K = 298.15;
  if (hev_battery_new(&v->battery, &b, &e)) fail_msg("%s", e.msg);
  double r_warm = hev_battery_r0_ohm(b);
  hev_battery_free(b);
  HEV_CHECK_REL(r_cold / r_warm, 4.4751, 1e-4);

  if (hev_procedure_run(v, HEV_PROC_COLD_FTP, NULL, r, &e)) fail_msg("%s", e.msg);
  assert_int_equal(r->nphases, 3);
  HEV_CHECK_REL(r->ambient_K, amb, 1e-15);
  HEV_CHECK_REL(r->phase[0].battery_K_start, amb, 0); /* soaked: starts at ambient */
  /* bags 1 + 2 (one run of 1369 s): the pack warms from its loss */
  double Q = r->phase[0].sum.audit.loss_J[HEV_LOSS_BATTERY] +
             r->phase[1].sum.audit.loss_J[HEV_LOSS_BATTERY];
  double dT = r->phase[1].battery_K_end - amb, t = 1369.0, tau = 287300.0 / 7.9;
  assert_true(Q > 0);
  assert_true(dT <= Q / C * (1 + 1e-9));
  assert_true(dT >= Q / C * (1 - t / tau));
  assert_true(r->phase[0].battery_K_end > amb && r->phase[1].battery_K_end > r->phase[0].battery_K_end);
  /* the soak: exponential toward ambient */
  HEV_CHECK_REL(r->phase[2].battery_K_start - amb, dT * 0.983637, 1e-6);
  /* the cold pack loses more in bag 1 than the same pack without the
   * temperature effect (R0 at its 25 C value): 4.8 times here, more than
   * the R0 factor since the current rises to give the same power at the
   * lower terminal voltage */
  v->battery.r0_arrhenius_K = 0;
  if (hev_procedure_run(v, HEV_PROC_COLD_FTP, NULL, w, &e)) fail_msg("%s", e.msg);
  double l_cold = r->phase[0].sum.audit.loss_J[HEV_LOSS_BATTERY];
  double l_ref = w->phase[0].sum.audit.loss_J[HEV_LOSS_BATTERY];
  print_message("battery loss bag 1: %.1f J cold, %.1f J without R0(T); dT bags 1+2 %.4f K\n",
                l_cold, l_ref, dT);
  assert_true(l_cold > l_ref);
  free(w);
  free(r);
  free(v);
}

/* The cold FTP's cabin: soaked to -7 C, heated toward its 22 C set point.
 * A conventional car heats it from the coolant (so its engine warms more
 * slowly than without a heater, and bag 1 costs more fuel); a BEV heats
 * it electrically, and its climate energy is the heat over heater_cop
 * plus the blower over the 1874 s driven (bags 1-3), to round-off. */
static void test_cold_ftp_cabin(void **state) {
  (void)state;
  hev_vehicle_params *v = load("midsize-sedan");
  hev_proc_result *r = malloc(sizeof *r), *w = malloc(sizeof *w);
  hev_err e;
  if (hev_procedure_run(v, HEV_PROC_COLD_FTP, NULL, r, &e)) fail_msg("%s", e.msg);
  HEV_CHECK_REL(r->cabin_K_start, 266.15, 0);
  HEV_CHECK_ABS(r->cabin_K_end, v->thermal.cabin_setpoint_K, 1e-6);
  assert_true(r->heater_W > 1000 && r->heater_W < v->thermal.heater_power_W);
  v->thermal.heater_power_W = 0;
  if (hev_procedure_run(v, HEV_PROC_COLD_FTP, NULL, w, &e)) fail_msg("%s", e.msg);
  assert_true(isnan(w->cabin_K_end));
  assert_true(r->phase[0].engine_K_end < w->phase[0].engine_K_end - 1.0);
  assert_true(r->phase[0].sum.fuel_kg > w->phase[0].sum.fuel_kg);
  free(v);
  v = load("midsize-bev");
  if (hev_procedure_run(v, HEV_PROC_COLD_FTP, NULL, r, &e)) fail_msg("%s", e.msg);
  double clim = 0;
  for (int i = 0; i < r->nphases; i++) clim += r->phase[i].climate_J;
  double t = 1874.0, want = r->heater_W * t / v->thermal.heater_cop + v->thermal.blower_power_W * t;
  HEV_CHECK_REL(clim, want, 1e-9);
  HEV_CHECK_ABS(r->cabin_K_end, v->thermal.cabin_setpoint_K, 1e-6);
  free(w);
  free(r);
  free(v);
}

/* A hybrid's catalyst heating (thermal.hybrid_catalyst_heating_s, 50 s
 * from a 20 C catalyst): at 25 C the window is 50 x (523.15 - 298.15) /
 * (523.15 - 293.15) = 48.913 s, i.e. 49 one-second steps of bag 1, at -7 C
 * 50 x 257 / 230 = 55.870 s (56 steps); none in the hot bags. With the
 * warm-up hold off (hybrid_warmup_K at -40 C), the held-on fuel is exactly
 * the window's steps x the hot map's fuel at 1300 rpm and no torque (the
 * cold friction's extra is its own bin); the prius-like's pack carries
 * every step of the window (no step needs the engine's power). */
static void test_catalyst_heating(void **state) {
  (void)state;
  hev_vehicle_params *v = load("prius-like");
  hev_proc_result *r = malloc(sizeof *r);
  hev_err e;
  v->thermal.hybrid_warmup_K = 233.15;
  if (hev_procedure_run(v, HEV_PROC_FTP75, NULL, r, &e)) fail_msg("%s", e.msg);
  HEV_CHECK_REL(r->phase[0].catalyst_heating_s, 49.0, 1e-12);
  HEV_CHECK_REL(r->phase[0].catalyst_heating_power_s, 0.0, 0);
  for (int i = 1; i < r->nphases; i++)
    HEV_CHECK_REL(r->phase[i].catalyst_heating_s + r->phase[i].catalyst_heating_power_s, 0.0, 0);
  hev_engine *g;
  if (hev_engine_new(&v->engine, &g, &e)) fail_msg("%s", e.msg);
  hev_engine_op op;
  hev_engine_eval(g, 1300.0 * HEV_RADPS_PER_RPM, 0.0, &op);
  hev_engine_free(g);
  assert_true(op.fuel_W > 1000.0);
  HEV_CHECK_REL(r->phase[0].warmup_idle_fuel_J, 49.0 * op.fuel_W, 1e-12);
  if (hev_procedure_run(v, HEV_PROC_COLD_FTP, NULL, r, &e)) fail_msg("%s", e.msg);
  HEV_CHECK_REL(r->phase[0].catalyst_heating_s + r->phase[0].catalyst_heating_power_s, 56.0, 1e-12);
  v->thermal.hybrid_cat_heat_s = 0.0; /* off: no window, no held-on fuel */
  if (hev_procedure_run(v, HEV_PROC_FTP75, NULL, r, &e)) fail_msg("%s", e.msg);
  HEV_CHECK_REL(r->phase[0].catalyst_heating_s, 0.0, 0);
  HEV_CHECK_REL(r->phase[0].warmup_idle_fuel_J, 0.0, 0);
  v->thermal.hybrid_cat_heat_s = 50.0;
  v->thermal.hybrid_cat_heat_radps = 0.5 * v->engine.speed_idle_radps;
  assert_int_equal(hev_procedure_run(v, HEV_PROC_FTP75, NULL, r, &e), HEV_EINVAL);
  assert_non_null(strstr(e.msg, "thermal.hybrid_catalyst_heating_rpm"));
  free(r);
  free(v);
}

/* The engine kept on for heat: at -7 C (below hybrid_heat_ambient_K) the
 * prius-like's engine is held on for its heater past the warm-up hold, and
 * its cabin ends warmer than without the hold (hybrid_heat_ambient_K at
 * -40 C), which leaves it more than 5 K below its set point: cabin_cold.
 * phev-parallel, electric through the cold FTP, idles under the warm-up
 * hold all along (its coolant never reaches 45 C), too little heat: its
 * cabin ends cold, and that is said. A conventional car has no hold. */
static void test_cold_ftp_heat_hold(void **state) {
  (void)state;
  hev_vehicle_params *v = load("prius-like");
  hev_proc_result *r = malloc(sizeof *r), *w = malloc(sizeof *w);
  hev_err e;
  if (hev_procedure_run(v, HEV_PROC_COLD_FTP, NULL, r, &e)) fail_msg("%s", e.msg);
  double hold = 0, hold_off = 0;
  for (int i = 0; i < r->nphases; i++) hold += r->phase[i].heat_hold_s;
  v->thermal.hybrid_heat_ambient_K = 233.15;
  if (hev_procedure_run(v, HEV_PROC_COLD_FTP, NULL, w, &e)) fail_msg("%s", e.msg);
  for (int i = 0; i < w->nphases; i++) hold_off += w->phase[i].heat_hold_s;
  assert_true(hold > 60.0);
  HEV_CHECK_REL(hold_off, 0.0, 0);
  assert_true(r->cabin_K_end > w->cabin_K_end + 2.0);
  assert_int_equal(r->cabin_cold, 0);
  assert_int_equal(w->cabin_cold, 1);
  HEV_CHECK_REL(w->cabin_setpoint_K, v->thermal.cabin_setpoint_K, 0);
  free(v);
  v = load("phev-parallel");
  hev_proc_options cd = hev_proc_options_default();
  cd.charge_balance = 0; /* charge depleting from soc_init (balanced it sustains, and warms) */
  if (hev_procedure_run(v, HEV_PROC_COLD_FTP, &cd, r, &e)) fail_msg("%s", e.msg);
  assert_true(r->phase[r->nphases - 1].engine_K_end < v->thermal.hybrid_warmup_K);
  assert_int_equal(r->cabin_cold, 1);
  if (hev_procedure_run(v, HEV_PROC_COLD_FTP, NULL, r, &e)) fail_msg("%s", e.msg);
  assert_true(r->charge_ok && !r->cabin_cold); /* the bracketed SAE J1711 search */
  free(v);
  v = load("midsize-sedan");
  if (hev_procedure_run(v, HEV_PROC_COLD_FTP, NULL, r, &e)) fail_msg("%s", e.msg);
  for (int i = 0; i < r->nphases; i++) HEV_CHECK_REL(r->phase[i].heat_hold_s, 0.0, 0);
  assert_int_equal(r->cabin_cold, 0);
  free(w);
  free(r);
  free(v);
}

/* 40 CFR 600.113 composite on the measured bags of EPA test ETKX91001800
 * (Mazda 3 2.0, MY2014; ../shared/validation/results.csv): bags 35.4160191,
 * 38.7566063, 43.1968289 mpg over 3.591 / 3.859 / 3.591 mi give cold
 * 37.071, hot 40.777 and FTP 39.096 mpg as the data's derived columns. */
static void test_composite_measured(void **state) {
  (void)state;
  double b1 = 35.4160191, b2 = 38.7566063, b3 = 43.1968289, d1 = 3.591, d2 = 3.859;
  double cold = (d1 + d2) / (d1 / b1 + d2 / b2), hot = (d1 + d2) / (d1 / b3 + d2 / b2);
  HEV_CHECK_ABS(cold, 37.071, 5e-4);
  HEV_CHECK_ABS(hot, 40.777, 5e-4);
  HEV_CHECK_ABS(hev_ftp_composite(cold, hot), 39.096, 5e-4);
  HEV_CHECK_REL(hev_ftp_composite(0, hot), 0, 0);
}

/* SAE J1711 Appendix C's regression by hand: E = 1.3, 2.9, 4.1, F = 11.7,
 * 6.9, 3.5 (un-round). sum E F = 15.21 + 20.01 + 14.35 = 49.57, sum E = 8.3,
 * sum F = 22.1, sum E^2 = 1.69 + 8.41 + 16.81 = 26.91; Sxy = 49.57 -
 * 8.3 x 22.1 / 3 = -34.72 / 3, Sxx = 26.91 - 8.3^2 / 3 = 11.84 / 3; S =
 * -Sxy / Sxx = 34.72 / 11.84 = 2.9324324324. Two equal E: no slope (NAN);
 * one run: NAN; two runs: the secant. */
static void test_nec_slope(void **state) {
  (void)state;
  double E[] = {1.3, 2.9, 4.1}, F[] = {11.7, 6.9, 3.5};
  HEV_CHECK_REL(hev_nec_slope(3, E, F), 34.72 / 11.84, 1e-12);
  assert_true(fabs(hev_nec_slope(3, E, F) - 2.9324324324) < 1e-9);
  HEV_CHECK_REL(hev_nec_slope(2, E, F), (11.7 - 6.9) / (2.9 - 1.3), 1e-12);
  double same[] = {2.0, 2.0};
  assert_true(isnan(hev_nec_slope(2, same, F)));
  assert_true(isnan(hev_nec_slope(1, E, F)));
}

/* The slope of the HEV_NEC_NEAR runs nearest to balance and the corrected
 * fuel's spread under it, recomputed from the listed runs. */
static void nec_extrapolation_by_hand(const hev_proc_result *r) {
  int used[HEV_NEC_RUNS_MAX] = {0};
  double e[HEV_NEC_NEAR], f[HEV_NEC_NEAR];
  assert_true(r->nec_runs > HEV_NEC_NEAR);
  for (int j = 0; j < HEV_NEC_NEAR; j++) {
    int m = -1;
    for (int i = 0; i < r->nec_runs; i++)
      if (!used[i] && (m < 0 || fabs(r->nec_run_J[i]) / r->nec_run_fuel_J[i] <
                                    fabs(r->nec_run_J[m]) / r->nec_run_fuel_J[m]))
        m = i;
    used[m] = 1, e[j] = r->nec_run_J[m], f[j] = r->nec_run_fuel_J[m];
  }
  double sn = hev_nec_slope(HEV_NEC_NEAR, e, f), F = r->fuel_J, E = r->net_battery_J;
  HEV_CHECK_REL(r->nec_S_near, sn, 1e-12);
  HEV_CHECK_REL(r->nec_spread, fabs(sn - r->nec_S) * fabs(E) / (F + r->nec_S * E), 1e-12);
  assert_true(r->nec_spread >= 0 && r->nec_spread < 0.05);
}

/* Every run started before the prep lies on one side of zero net energy
 * (the prep brings the pack to the same charge from any start); the first
 * run whose measured run starts at a SOC set after the prep (procedure_balance.c
 * cross_zero) starts there at s - 2 (s - s_end) of the prep-started run
 * nearest to balance, whose measured run went from s to s_end: that run
 * again (the vehicle's soc_init at its start, no balance) gives both by
 * hand; a later one lies on the other side, so the runs bracket zero. */
static void nec_cross_by_hand(const hev_vehicle_params *v, int proc, const hev_proc_result *r) {
  int first = -1, b = 0, other = 0;
  for (int i = 0; i < r->nec_runs && first < 0; i++)
    if (!isnan(r->nec_run_soc_test[i])) first = i;
  assert_true(first > 0 && r->nec_bracketed);
  for (int i = 0; i < first; i++) {
    assert_true(r->nec_run_J[i] > 0);
    if (fabs(r->nec_run_J[i]) / r->nec_run_fuel_J[i] < fabs(r->nec_run_J[b]) / r->nec_run_fuel_J[b])
      b = i;
  }
  for (int i = first; i < r->nec_runs; i++) other |= r->nec_run_J[i] < 0;
  assert_true(other);
  hev_vehicle_params *w = malloc(sizeof *w);
  hev_proc_result *q = malloc(sizeof *q);
  hev_proc_options o = hev_proc_options_default();
  hev_err e;
  *w = *v;
  w->battery.soc_init = r->nec_run_soc0[b];
  o.charge_balance = 0;
  HEV_CHECK_RC(hev_procedure_run(w, proc, &o, q, &e), HEV_OK);
  HEV_CHECK_REL(q->net_battery_J, r->nec_run_J[b], 1e-12); /* b's run */
  double s1 = q->soc_initial - 2 * (q->soc_initial - q->soc_final);
  if (s1 < v->battery.soc_min) s1 = v->battery.soc_min;
  HEV_CHECK_REL(r->nec_run_soc_test[first], s1, 1e-12);
  free(q), free(w);
}

/* A hybrid whose SC03 cannot be balanced by its initial SOC (sonata-hybrid:
 * its prep leaves the pack at the same charge from any start, and the A/C
 * then takes ~0.12 kWh from it): runs whose measured run starts at a SOC set
 * after the prep bracket zero net energy; the figure is the run nearest to
 * balance with its fuel + S x its net energy, S the regression over the
 * runs listed; in one phase the mpg is the uncorrected one x F / (F + S E).
 * The mild hybrid's pack gave the same from any start before the prep (no
 * exchange: S < 1, not balanced before the runs set after the prep); with
 * them it is corrected as well. The audit of the phase is the raw run's (it
 * closes: test_audit_closes). */
static void nec_corrected_by_hand(const hev_proc_result *r) {
  assert_true(!r->charge_ok && r->charge_method == HEV_CHARGE_CORRECTED);
  assert_true(r->nec_runs >= 3 && r->nec_S >= HEV_NEC_S_MIN && r->nec_S <= HEV_NEC_S_MAX);
  HEV_CHECK_REL(r->nec_S, hev_nec_slope(r->nec_runs, r->nec_run_J, r->nec_run_fuel_J), 1e-12);
  int held = -1;
  for (int i = 0; i < r->nec_runs; i++) { /* the reported run is the nearest to balance */
    assert_true(fabs(r->nec_fraction) <= fabs(r->nec_run_J[i]) / r->nec_run_fuel_J[i] + 1e-15);
    if (r->nec_run_J[i] == r->net_battery_J) held = i;
  }
  assert_true(held >= 0 && !isnan(r->nec_soc_test));
  HEV_CHECK_REL(r->nec_soc_test, r->nec_run_soc_test[held], 1e-15);
  HEV_CHECK_REL(r->soc_initial, r->nec_soc_test, 1e-12); /* its measured run started there */
  double F = r->fuel_J, E = r->net_battery_J;
  HEV_CHECK_REL(r->result_mpg, r->result_mpg_uncorrected * F / (F + r->nec_S * E), 1e-12);
  HEV_CHECK_REL(r->result_mpg_uncorrected, r->phase[0].mpg, 1e-12);
}

static void test_nec_correction(void **state) {
  (void)state;
  hev_proc_result *r = malloc(sizeof *r);
  hev_err e;
  const char *names[] = {"sonata-hybrid", "mild-hybrid"};
  for (int k = 0; k < 2; k++) {
    hev_vehicle_params *v = load(names[k]);
    HEV_CHECK_RC(hev_procedure_run(v, HEV_PROC_SC03, NULL, r, &e), HEV_OK);
    nec_corrected_by_hand(r);
    assert_true(r->nec_fit_rms < 0.01); /* the runs lie on a line (within J1711's 1 %) */
    nec_extrapolation_by_hand(r);
    nec_cross_by_hand(v, HEV_PROC_SC03, r);
    free(v);
  }
  free(r);
}

/* The first n phases of a cold-transmission run: the audit closes with the
 * gearbox's bin, the gearbox costs fuel, the oil warms and stays below 80 C. */
static void cold_gearbox_phases(const hev_proc_result *r, int n) {
  for (int k = 0; k < n; k++) {
    const hev_phase *ph = &r->phase[k];
    if (!(fabs(ph->residual_J) < 1e-6 * ph->sum.audit.traction_J))
      fail_msg("%s: residual %g J", ph->name, ph->residual_J);
    assert_true(ph->gearbox_fuel_J > 0);
    assert_true(ph->gearbox_K_end > ph->gearbox_K_start && ph->gearbox_K_end < 353.15);
  }
}

/* The cold transmission (thermal.gearbox_model): each phase's audit closes
 * with its bin, it costs fuel in every FTP bag (the oil still below 80 C in
 * bag 3), the 10 min soak cools the oil as the engine's exponential, the
 * result is the thermal-off one plus the bins; refused with a battery or a
 * CVT, naming the key. */
static void test_cold_gearbox(void **state) {
  (void)state;
  hev_vehicle_params *v = load("midsize-sedan");
  hev_proc_result *r = malloc(sizeof *r);
  hev_err e;
  assert_true(v->gearbox.type == HEV_GEARBOX_AUTOMATIC || v->gearbox.type == HEV_GEARBOX_MANUAL);
  v->thermal.gearbox_model = 1;
  if (hev_procedure_run(v, HEV_PROC_FTP75, NULL, r, &e)) fail_msg("%s", e.msg);
  cold_gearbox_phases(r, 3);
  HEV_CHECK_REL(r->phase[0].gearbox_K_start, 298.15, 1e-14);
  HEV_CHECK_REL(r->phase[2].gearbox_K_start,
                298.15 + (r->phase[1].gearbox_K_end - 298.15) * exp(-600 / (2.4 * 3600)), 1e-12);
  hev_proc_result *h = malloc(sizeof *h);
  v->thermal.gearbox_model = 0;
  if (hev_procedure_run(v, HEV_PROC_FTP75, NULL, h, &e)) fail_msg("%s", e.msg);
  assert_true(isnan(h->phase[0].gearbox_K_end) && h->phase[0].gearbox_fuel_J == 0);
  for (int k = 0; k < 3; k++) /* the gearbox is an overlay: the hot run is unchanged */
    HEV_CHECK_REL(r->phase[k].sum.audit.fuel_J - r->phase[k].gearbox_fuel_J,
                  h->phase[k].sum.audit.fuel_J, 1e-12);
  v->thermal.gearbox_model = 1;
  v->gearbox.type = HEV_GEARBOX_CVT;
  HEV_CHECK_RC(hev_procedure_run(v, HEV_PROC_FTP75, NULL, r, &e), HEV_EINVAL);
  assert_non_null(strstr(e.msg, "thermal.gearbox_model"));
  free(v);
  v = load("prius-like"); /* a power split: no stepped gearbox */
  v->thermal.gearbox_model = 1;
  HEV_CHECK_RC(hev_procedure_run(v, HEV_PROC_FTP75, NULL, r, &e), HEV_EINVAL);
  assert_non_null(strstr(e.msg, "thermal.gearbox_model"));
  free(v);
  free(h);
  free(r);
}

/* The cold transmission of a parallel (P2) hybrid: the audit closes in every
 * bag, the gearbox costs fuel in each (the engine-driven steps at the
 * engine's marginal fuel, the electrically driven ones priced at the bag's
 * fuel per unit of that work), the oil warms, and it is an overlay: the
 * composite's run without it plus the bins (the charge balance finds the
 * same initial SOC, so the hot run is the same); refused in a
 * charge-depleting test. */
static void test_cold_gearbox_parallel(void **state) {
  (void)state;
  hev_vehicle_params *v = load("sonata-hybrid");
  hev_proc_result *r = malloc(sizeof *r), *h = malloc(sizeof *h);
  hev_err e;
  assert_true(v->gearbox.type == HEV_GEARBOX_AUTOMATIC);
  if (hev_procedure_run(v, HEV_PROC_FTP75, NULL, h, &e)) fail_msg("%s", e.msg);
  v->thermal.gearbox_model = 1;
  if (hev_procedure_run(v, HEV_PROC_FTP75, NULL, r, &e)) fail_msg("%s", e.msg);
  cold_gearbox_phases(r, 4);
  for (int k = 0; k < 4; k++) {
    const hev_phase *ph = &r->phase[k];
    HEV_CHECK_REL(ph->sum.audit.fuel_J - ph->gearbox_fuel_J, h->phase[k].sum.audit.fuel_J, 1e-12);
  }
  assert_true(r->result_mpg < h->result_mpg);
  /* not in a charge-depleting test: its electric part would not reach the pack
     (given a plug, battery.plug_in, which the test needs first) */
  v->battery.plug_in = 1;
  HEV_CHECK_RC(hev_procedure_run(v, HEV_PROC_CD_UDDS, NULL, r, &e), HEV_EINVAL);
  assert_non_null(strstr(e.msg, "thermal.gearbox_model"));
  free(v);
  free(h);
  free(r);
}

/* The oil-to-coolant heat exchanger (thermal.gearbox_warmer_W_per_K): the
 * audit still closes in every bag, the oil ends every bag warmer and the cold
 * gearbox costs less fuel in each than with the gearbox's own loss alone. */
static void test_gearbox_warmer(void **state) {
  (void)state;
  hev_vehicle_params *v = load("midsize-sedan");
  hev_proc_result *r = malloc(sizeof *r), *w = malloc(sizeof *w);
  hev_err e;
  v->thermal.gearbox_model = 1;
  if (hev_procedure_run(v, HEV_PROC_FTP75, NULL, r, &e)) fail_msg("%s", e.msg);
  v->thermal.gearbox_warmer_WpK = 190.0;
  if (hev_procedure_run(v, HEV_PROC_FTP75, NULL, w, &e)) fail_msg("%s", e.msg);
  for (int k = 0; k < 3; k++) {
    const hev_phase *ph = &w->phase[k];
    if (!(fabs(ph->residual_J) < 1e-6 * ph->sum.audit.traction_J))
      fail_msg("%s: residual %g J", ph->name, ph->residual_J);
    assert_true(ph->gearbox_K_end > r->phase[k].gearbox_K_end);
    assert_true(ph->gearbox_fuel_J < r->phase[k].gearbox_fuel_J);
  }
  free(v);
  free(w);
  free(r);
}

static void test_bad_input(void **state) {
  (void)state;
  hev_vehicle_params *v = load("midsize-sedan");
  hev_proc_result *r = malloc(sizeof *r);
  hev_proc_options o = hev_proc_options_default();
  hev_err e;
  o.ambient_K = 400;
  HEV_CHECK_RC(hev_procedure_run(v, HEV_PROC_FTP75, &o, r, &e), HEV_ERANGE);
  assert_non_null(strstr(e.msg, "ambient"));
  o.ambient_K = NAN;
  HEV_CHECK_RC(hev_procedure_run(v, HEV_PROC_N, &o, r, &e), HEV_EINVAL);
  o.hfet_after = HEV_HFET_AFTER_NONE; /* a result's value, not an option */
  HEV_CHECK_RC(hev_procedure_run(v, HEV_PROC_HWFET, &o, r, &e), HEV_EINVAL);
  assert_non_null(strstr(e.msg, "hfet_after"));
  o.hfet_after = HEV_HFET_AFTER_FTP;
  free(v);
  v = load("fuelcell-car"); /* hydrogen is neither fuel nor wall electricity */
  for (int q = 0; q < HEV_PROC_N; q++) {
    HEV_CHECK_RC(hev_procedure_run(v, q, &o, r, &e), HEV_EINVAL);
    assert_non_null(strstr(e.msg, "fuel-cell vehicle"));
  }
  int p;
  HEV_CHECK_RC(hev_procedure_find("ftp-75", &p, &e), HEV_ENOTFOUND);
  assert_non_null(strstr(e.msg, "cold-ftp"));
  HEV_CHECK_RC(hev_procedure_find("US06", &p, &e), HEV_OK);
  assert_int_equal(p, HEV_PROC_US06);
  free(r);
  free(v);
}

/* Utility factors against the regulation's own tables, 40 CFR 600.116-12
 * (eCFR, 89 FR 28204, Apr. 2024). (c)(1): cumulative fleet UF, MY2030 and
 * earlier, at the end of each UDDS phase (city curve) and HFET (highway
 * curve), and MY2031 on (ND 583), printed to 3 decimals: within one unit of
 * the last digit (the table's own distances are rounded to 0.01 mi). (c)(3):
 * labeling, multi-day individual UF at the equivalent 5-cycle distance,
 * printed to 2 decimals: within one unit. The labeling table jumps by 0.03 at
 * 78.09 schedule miles where the equation (and the table's neighbours) give
 * about 0.013, so its last five UDDS rows are not compared (docs/procedures.md). */
static void check_table(int kind, const double (*t)[2], int n, double tol) {
  for (int i = 0; i < n; i++) {
    double u = hev_utility_factor(kind, t[i][0]);
    if (fabs(u - t[i][1]) > tol)
      fail_msg("UF kind %d at %.2f mi: %.5f, table %.3f", kind, t[i][0], u, t[i][1]);
  }
}

static void test_uf_tables(void **state) {
  (void)state;
  static const double city[][2] = {
      {3.59, .125},  {7.45, .243},  {11.04, .338}, {14.90, .426}, {18.49, .497},
      {22.35, .563}, {25.94, .616}, {29.80, .666}, {33.39, .705}, {37.25, .742},
      {40.84, .772}, {44.70, .800}, {48.29, .822}, {52.15, .843}, {55.74, .859},
      {59.60, .875}, {63.19, .888}, {67.05, .900}, {70.64, .909}};
  static const double hwy[][2] = {{10.3, .123}, {20.6, .240}, {30.9, .345}, {41.2, .437},
                                  {51.5, .516}, {61.8, .583}, {72.1, .639}};
  static const double city31[][2] = {{3.59, .062}, {7.45, .125}, {11.04, .178}, {22.35, .324},
                                     {40.84, .500}, {70.64, .679}};
  static const double hwy31[][2] = {{10.3, .168}, {20.6, .303}, {41.2, .503}, {72.1, .685}};
  static const double label[][2] = { /* equivalent 5-cycle miles, cumulative UF */
      {2.51, .08},  {5.22, .15},  {7.73, .22},  {10.43, .28}, {12.94, .33}, {15.65, .38},
      {18.16, .43}, {20.86, .47}, {23.37, .50}, {26.08, .54}, {28.59, .57}, {31.29, .60},
      {33.80, .62}, {36.51, .65}, {39.02, .67}, {41.72, .69}, {44.23, .71}, {46.94, .72},
      {49.45, .74}, {52.15, .75}};
  static const double label_hwy[][2] = {{7.21, .21},  {14.42, .36}, {21.63, .48}, {28.84, .57},
                                        {36.05, .64}, {43.26, .70}, {50.47, .75}, {57.68, .78},
                                        {64.89, .81}, {72.10, .83}, {79.31, .85}};
  check_table(HEV_UF_FLEET_CITY, city, 19, 1e-3);
  check_table(HEV_UF_FLEET_HIGHWAY, hwy, 7, 1e-3);
  check_table(HEV_UF_FLEET_2031, city31, 6, 1e-3);
  check_table(HEV_UF_FLEET_2031, hwy31, 4, 1e-3);
  check_table(HEV_UF_LABEL, label, 20, 1e-2);
  check_table(HEV_UF_LABEL, label_hwy, 11, 1e-2);
  HEV_CHECK_REL(hev_utility_factor(HEV_UF_LABEL, 0), 0, 0);
  HEV_CHECK_REL(hev_j2841_fleet_uf(23.7), hev_utility_factor(HEV_UF_FLEET_CITY, 23.7), 0);
  /* by hand at an un-round distance: x = 23.7/399, city curve */
  double x = 23.7 / 399, c[9] = {14.86, 2.965, -84.05, 153.7, -43.59, -96.94, 14.47, 91.70, -46.36};
  double sum = 0;
  for (int i = 0; i < 9; i++) sum += c[i] * pow(x, i + 1);
  HEV_CHECK_REL(hev_utility_factor(HEV_UF_FLEET_CITY, 23.7), 1 - exp(-sum), 1e-13);
}

/* BEV range: ends where the trace is lost, the energy used stays within the
 * usable window, the audit closes; an engine car is refused; a PHEV's CD test
 * reaches charge sustaining. */
/* cd-hwfet on the plug-in: its engine does not start in the charge-depleting
 * cycles, so they carry no cold-start fuel (the hybrids' key-on catalyst
 * heating and warm-up hold wait for the first start: they had booked 5.5 MJ
 * of idle fuel in cd-udds' charge depletion before); the first start (in the
 * charge-sustaining cycle) comes after the CD range and lights the catalyst
 * then; Rcda = Rcdc x (FC_cs - FC_cd) / FC_cs from the phases by hand. */
static void cd_hwfet_waits_for_engine(const hev_vehicle_params *v, hev_proc_result *r) {
  hev_err e;
  if (hev_procedure_run(v, HEV_PROC_CD_HWFET, NULL, r, &e)) fail_msg("%s", e.msg);
  const hev_phase *cd = &r->phase[0], *cs = &r->phase[1];
  assert_int_equal(r->nphases, 2);
  assert_true(cd->fuel_gal == 0 && cd->warmup_idle_fuel_J == 0 && cd->catalyst_fuel_J == 0 &&
              cd->catalyst_heating_s == 0 && cd->friction_fuel_J == 0);
  assert_true(cs->catalyst_fuel_J > 0 && r->engine_start_mi > r->cd_range_mi &&
              r->engine_start_mi < r->cd_range_mi + cs->distance_mi);
  double fcs = cs->fuel_gal / cs->distance_mi, fcd = cd->fuel_gal / cd->distance_mi;
  HEV_CHECK_REL(r->cd_actual_range_mi, cd->distance_mi * (fcs - fcd) / fcs, 1e-12);
  HEV_CHECK_REL(r->cd_wall_kWh_per_100mi,
                100 * cd->sum.audit.battery_J / v->battery.charger_efficiency / 3.6e6 / cd->distance_mi,
                1e-12);
  HEV_CHECK_REL(r->utility_factor, hev_utility_factor(HEV_UF_FLEET_HIGHWAY, r->cd_range_mi), 1e-12);
}

static void test_range(void **state) {
  (void)state;
  hev_vehicle_params *v = load("midsize-bev");
  hev_proc_result *r = malloc(sizeof *r);
  hev_err e;
  if (hev_procedure_run(v, HEV_PROC_RANGE_UDDS, NULL, r, &e)) fail_msg("%s", e.msg);
  assert_int_equal(r->range_end, 1);
  const hev_battery_params *b = &v->battery;
  double usable_J = b->capacity_As * b->cells_parallel * b->cells_series * b->ocv_V *
                    (b->soc_max - b->soc_min);
  assert_true(r->phase[0].sum.audit.battery_J < 1.2 * usable_J);
  assert_true(fabs(r->phase[0].residual_J) < 1e-6 * r->phase[0].sum.audit.traction_J);
  HEV_CHECK_REL(r->recharge_kWh, r->phase[0].sum.audit.battery_J / v->battery.charger_efficiency / 3.6e6, 1e-12);
  free(v);
  v = load("midsize-sedan");
  HEV_CHECK_RC(hev_procedure_run(v, HEV_PROC_RANGE_HWFET, NULL, r, &e), HEV_EINVAL);
  assert_non_null(strstr(e.msg, "battery"));
  free(v);
  v = load("phev-parallel");
  if (hev_procedure_run(v, HEV_PROC_CD_UDDS, NULL, r, &e)) fail_msg("%s", e.msg);
  assert_int_equal(r->range_end, 1);
  assert_true(r->cd_range_mi > 0 && r->utility_factor > 0 && r->utility_factor < 1);
  /* sequential weights sum to the cumulative UF at the CD range */
  HEV_CHECK_REL(r->utility_factor, hev_utility_factor(HEV_UF_FLEET_CITY, r->cd_range_mi), 1e-12);
  HEV_CHECK_REL(r->utility_factor_label, hev_utility_factor(HEV_UF_LABEL, 0.7 * r->cd_range_mi),
                1e-12);
  assert_true(r->utility_factor_label < r->utility_factor); /* 0.7 x distance */
  double cs_mpg = r->phase[r->nphases - 1].mpg;
  assert_true(r->uf_mpg > cs_mpg && r->uf_label_mpg > cs_mpg && r->uf_mpg > r->uf_label_mpg);
  for (int k = 0; k < r->nphases; k++)
    assert_true(fabs(r->phase[k].residual_J) < 1e-6 * r->phase[k].sum.audit.traction_J);
  cd_hwfet_waits_for_engine(v, r);
  free(v);
  /* the mild hybrid's first UDDS is already charge sustaining: no
     charge-depleting phase, so no CD range, no recharge, UF 0 and the
     weighted figures the sustaining cycle's (its range and recharge were
     that cycle's 7.45 mi and pack energy) */
  v = load("mild-hybrid");
  /* a hybrid without a plug: refused naming the key (its first UDDS's drain
     from soc_max was counted as charge depletion) */
  HEV_CHECK_RC(hev_procedure_run(v, HEV_PROC_CD_UDDS, NULL, r, &e), HEV_EINVAL);
  assert_non_null(strstr(e.msg, "battery.plug_in"));
  v->battery.plug_in = 1;
  if (hev_procedure_run(v, HEV_PROC_CD_UDDS, NULL, r, &e)) fail_msg("%s", e.msg);
  assert_int_equal(r->nphases, 1);
  assert_true(r->cd_range_mi == 0 && r->recharge_kWh == 0 && r->utility_factor == 0);
  HEV_CHECK_REL(r->uf_mpg, r->phase[0].mpg, 1e-12);
  free(v);
  free(r);
}

/* SAE J1634 multi-cycle test against the full-depletion single-cycle test
 * of the same BEV: the two methods estimate the same range, so the MCT's
 * UDDS and HFET ranges agree with range-udds / range-hwfet within 2 %; the
 * MCT's own arithmetic by hand from its phases; the end-of-test cycle at most
 * 20 % of the distance (J1634 8.3.3); a pack too small for the sequence is a
 * reported error naming the phase, an engine vehicle is refused. */
static void test_mct(void **state) {
  (void)state;
  hev_vehicle_params *v = load("midsize-bev");
  hev_proc_result *r = malloc(sizeof *r), *s = malloc(sizeof *s);
  hev_err e;
  if (hev_procedure_run(v, HEV_PROC_RANGE_MCT, NULL, r, &e)) fail_msg("%s", e.msg);
  assert_int_equal(r->nphases, 8);
  assert_int_equal(r->range_end, 1);
  /* UBE = the phases' DC energy (stored less the pack's loss, 40 CFR
     600.116-12(a)(8)); the recharge = their stored energy / charger, shared
     out to the cycles by their DC energy (SAE J1634) */
  double ube = 0, stored = 0, uj = 0, umi = 0, hj = 0, hmi = 0, mi = 0;
  for (int k = 0; k < 8; k++) {
    const hev_phase *p = &r->phase[k];
    double dc = p->sum.audit.battery_J - p->sum.audit.loss_J[HEV_LOSS_BATTERY];
    ube += dc, stored += p->sum.audit.battery_J, mi += p->distance_mi;
    if (k == 0 || k == 2 || k == 4 || k == 6) uj += dc, umi += p->distance_mi;
    if (k == 1 || k == 5) hj += dc, hmi += p->distance_mi;
    assert_true(fabs(p->residual_J) < 1e-6 * p->sum.audit.traction_J);
  }
  double eta = v->battery.charger_efficiency;
  assert_true(ube < 0.995 * stored && ube > 0.95 * stored); /* the pack's loss */
  HEV_CHECK_REL(r->usable_battery_kWh, ube / 3.6e6, 1e-12);
  HEV_CHECK_REL(r->recharge_kWh, stored / eta / 3.6e6, 1e-12);
  HEV_CHECK_REL(r->range_mi, ube / (uj / umi), 1e-12);
  HEV_CHECK_REL(r->range_highway_mi, ube / (hj / hmi), 1e-12);
  HEV_CHECK_REL(r->wall_kWh_per_100mi, 100 * uj / umi * (stored / eta / ube) / 3.6e6, 1e-12);
  HEV_CHECK_REL(r->wall_kWh_per_100mi_highway, 100 * hj / hmi * (stored / eta / ube) / 3.6e6, 1e-12);
  HEV_CHECK_REL(r->mct_total_mi, mi, 1e-12);
  assert_true(r->mct_csc_end_mi <= 0.2 * r->mct_total_mi && r->mct_csc_end_mi > 0);
  if (hev_procedure_run(v, HEV_PROC_RANGE_UDDS, NULL, s, &e)) fail_msg("%s", e.msg);
  HEV_CHECK_REL(r->range_mi, s->range_mi, 0.02);
  if (hev_procedure_run(v, HEV_PROC_RANGE_HWFET, NULL, s, &e)) fail_msg("%s", e.msg);
  HEV_CHECK_REL(r->range_highway_mi, s->range_mi, 0.02);
  v->battery.capacity_As *= 0.15; /* about 30 mi: runs out before the end-of-test cycle */
  HEV_CHECK_RC(hev_procedure_run(v, HEV_PROC_RANGE_MCT, NULL, r, &e), HEV_ERANGE);
  assert_non_null(strstr(e.msg, "cannot complete"));
  free(v);
  v = load("midsize-sedan");
  HEV_CHECK_RC(hev_procedure_run(v, HEV_PROC_RANGE_MCT, NULL, r, &e), HEV_EINVAL);
  free(v);
  free(r);
  free(s);
}

/* The trace for figures: bag ends on the test's clock (the 600 s soak
 * included), one point per step, the last engine temperature the last bag's. */
static void test_trace(void **state) {
  (void)state;
  hev_vehicle_params *v = load("midsize-sedan");
  hev_proc_result *r = malloc(sizeof *r);
  hev_proc_options o = hev_proc_options_default();
  hev_proc_trace tr = {0};
  hev_err e;
  o.trace = &tr;
  if (hev_procedure_run(v, HEV_PROC_FTP75, &o, r, &e)) fail_msg("%s", e.msg);
  assert_int_equal(tr.nbound, 3);
  HEV_CHECK_ABS(tr.bound_s[0], 505, 1e-9);
  HEV_CHECK_ABS(tr.bound_s[1], 1369, 1e-9);
  HEV_CHECK_ABS(tr.bound_s[2], 1369 + 600 + 505, 1e-9);
  int steps = 0;
  for (int k = 0; k < r->nphases; k++) steps += r->phase[k].sum.steps;
  assert_int_equal(tr.n, steps);
  HEV_CHECK_ABS(tr.engine_C[tr.n - 1], r->phase[2].engine_K_end - 273.15, 1e-9);
  hev_proc_trace_free(&tr);
  free(r);
  free(v);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_thermal_off_is_hot_run),
      cmocka_unit_test(test_audit_closes),
      cmocka_unit_test(test_soak_between_bags),
      cmocka_unit_test(test_battery_soak),
      cmocka_unit_test(test_cold_ftp_cabin),
      cmocka_unit_test(test_catalyst_heating),
      cmocka_unit_test(test_cold_ftp_heat_hold),
      cmocka_unit_test(test_composite_measured),
      cmocka_unit_test(test_nec_slope),
      cmocka_unit_test(test_nec_correction),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_cold_gearbox),
    cmocka_unit_test(test_cold_gearbox_parallel),
      cmocka_unit_test(test_gearbox_warmer),
      cmocka_unit_test(test_uf_tables),
      cmocka_unit_test(test_mct),
      cmocka_unit_test(test_trace),
      cmocka_unit_test(test_range),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
