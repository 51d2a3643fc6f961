/* The procedure runner: one run over a cycle with the engine thermal model
 * stepped alongside, split into phases at given times, the thermal fuel and
 * climate energy booked per phase, the battery's lumped temperature carried
 * through soaks. */
#include "procedure_internal.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "hevsim/units.h"

/* The additive totals of `a` plus sg times those of `b` (sg = -1: a later
 * snapshot of the same run minus an earlier one). */
/* The additive totals of a summary: runs of doubles and of counts, by
 * offset and length (one table instead of a line per field). */
typedef struct sum_run {
  size_t off;
  int n;
} sum_run;
#define RUN(f, n) {offsetof(hev_summary, f), n}
static const sum_run sum_real[] = {
    RUN(duration_s, 1), RUN(distance_m, 1), RUN(fuel_kg, 1), RUN(hydrogen_kg, 1),
    RUN(mode_time_s, HEV_MODE_N), RUN(mode_energy_J, HEV_MODE_N), RUN(drive_mode_time_s, HEV_DRIVE_MODE_N),
    RUN(audit.fuel_J, 1), RUN(audit.battery_J, 1), RUN(audit.store_J, 1), RUN(audit.aero_J, 1),
    RUN(audit.rolling_J, 1), RUN(audit.grade_J, 1), RUN(audit.kinetic_J, 1), RUN(audit.traction_J, 1),
    RUN(audit.braking_J, 1), RUN(audit.regen_J, 1), RUN(audit.loss_J, HEV_LOSS_N)};
static const sum_run sum_count[] = {RUN(steps, 1), RUN(engine_starts, 1), RUN(clipped_steps, 1), RUN(miss_steps, 1)};
#undef RUN

static void summary_axpy(hev_summary *out, const hev_summary *a, const hev_summary *b, double sg) {
  hev_summary t; /* built aside: out may be a or b */
  memset(&t, 0, sizeof t);
  int isg = sg < 0 ? -1 : 1;
  for (size_t r = 0; r < sizeof sum_real / sizeof sum_real[0]; r++) {
    double *o = (double *)((char *)&t + sum_real[r].off);
    const double *x = (const double *)((const char *)a + sum_real[r].off);
    const double *y = (const double *)((const char *)b + sum_real[r].off);
    for (int i = 0; i < sum_real[r].n; i++) o[i] = x[i] + sg * y[i];
  }
  for (size_t r = 0; r < sizeof sum_count / sizeof sum_count[0]; r++) {
    int *o = (int *)((char *)&t + sum_count[r].off);
    const int *x = (const int *)((const char *)a + sum_count[r].off);
    const int *y = (const int *)((const char *)b + sum_count[r].off);
    o[0] = x[0] + isg * y[0];
  }
  *out = t;
}

static void summary_sub(hev_summary *o, const hev_summary *a, const hev_summary *b) {
  summary_axpy(o, a, b, -1.0);
}

/* The thermal bins' fuel of a phase (booked on top of the hot run's). */
static double thermal_fuel_J(const hev_phase *ph) {
  return ph->friction_fuel_J + ph->gearbox_fuel_J + ph->catalyst_fuel_J + ph->warmup_idle_fuel_J;
}

/* A hybrid's electrically driven cold-gearbox work of the phase at the fuel
 * per unit of it of the phase's engine-driven steps: the pack's energy is
 * the engine's in a charge-sustaining test (the machine's and the pack's
 * losses on that way are not counted: a lower bound). */
static double gearbox_off_fuel_J(const proc_ctx *c) {
  return c->gb_on_J[0] > 0 ? c->gb_off_J * c->gb_on_J[1] / c->gb_on_J[0] : 0.0;
}

/* Phase `b` appended to `acc` (the same vehicle, one after the other). */
void proc_phase_add(proc_ctx *c, hev_phase *acc, const hev_phase *b) {
  if (!acc->sum.steps) {
    *acc = *b;
    return;
  }
  double soc0 = acc->sum.soc_initial, mn = fmin(acc->sum.soc_min, b->sum.soc_min),
         mx = fmax(acc->sum.soc_max, b->sum.soc_max), cd = acc->sum.cycle_distance_m + b->sum.cycle_distance_m;
  double miss = fmax(acc->sum.miss_max_mps, b->sum.miss_max_mps);
  hev_summary s;
  summary_axpy(&s, &acc->sum, &b->sum, 1.0);
  s.cycle_distance_m = cd;
  s.soc_initial = soc0, s.soc_min = mn, s.soc_max = mx, s.miss_max_mps = miss;
  hev_summary_finish(&s, &c->v, acc->name, c->density_kgpL, b->sum.soc_final, 0.0);
  acc->friction_fuel_J += b->friction_fuel_J;
  acc->gearbox_fuel_J += b->gearbox_fuel_J;
  acc->catalyst_fuel_J += b->catalyst_fuel_J;
  acc->warmup_idle_fuel_J += b->warmup_idle_fuel_J;
  acc->catalyst_heating_s += b->catalyst_heating_s;
  acc->catalyst_heating_power_s += b->catalyst_heating_power_s;
  acc->heat_hold_s += b->heat_hold_s;
  acc->ptc_J += b->ptc_J;
  acc->ptc_heat_J += b->ptc_heat_J;
  acc->climate_J += b->climate_J;
  s.audit.residual_J -= thermal_fuel_J(acc);
  acc->sum = s;
  acc->residual_J = s.audit.residual_J;
  acc->t_end_s = b->t_end_s;
  acc->engine_K_end = b->engine_K_end;
  acc->gearbox_K_end = b->gearbox_K_end;
  acc->battery_K_end = b->battery_K_end;
  acc->distance_mi = s.distance_m / HEV_M_PER_MI;
  acc->fuel_gal = s.fuel_L / HEV_L_PER_GAL_US;
  acc->mpg = acc->fuel_gal > 0 ? acc->distance_mi / acc->fuel_gal : 0.0;
  acc->battery_Wh_per_mi = acc->distance_mi > 0 ? s.audit.battery_J / HEV_J_PER_WH / acc->distance_mi : 0;
}

/* Close a phase: totals since the last split, the thermal fuel added to the
 * fuel, derived figures, the audit residual with the thermal bins. */
static void phase_close(proc_ctx *c, hev_sim *sim, hev_phase *ph, const hev_summary *start,
                        double soc_start, double cyc_dist_m) {
  hev_summary now;
  hev_sim_summary(sim, &now);
  hev_summary *s = &ph->sum;
  summary_sub(s, &now, start);
  s->cycle_distance_m = cyc_dist_m;
  ph->gearbox_fuel_J += gearbox_off_fuel_J(c);
  double thermal_J = thermal_fuel_J(ph);
  s->audit.fuel_J += thermal_J;
  if (c->lhv_Jpkg > 0) s->fuel_kg += thermal_J / c->lhv_Jpkg;
  s->soc_initial = soc_start;
  s->soc_min = c->soc_min;
  s->soc_max = c->soc_max;
  s->miss_max_mps = now.miss_max_mps;
  hev_summary_finish(s, &c->v, ph->name, c->density_kgpL, now.soc_final, 0.0);
  s->audit.residual_J -= thermal_J; /* the thermal bins are sinks too */
  ph->residual_J = s->audit.residual_J;
  ph->distance_mi = s->distance_m / HEV_M_PER_MI;
  ph->fuel_gal = s->fuel_L / HEV_L_PER_GAL_US;
  ph->mpg = ph->fuel_gal > 0 ? ph->distance_mi / ph->fuel_gal : 0.0;
  ph->battery_Wh_per_mi = ph->distance_mi > 0 ? s->audit.battery_J / HEV_J_PER_WH / ph->distance_mi : 0;
  ph->engine_K_end = c->th.engine_K;
  ph->gearbox_K_end = c->gearbox_cold ? c->th.gearbox_K : (double)NAN;
  ph->battery_K_end = c->battery_K;
}

static double cycle_dist(const hev_cycle *cy, double t0, double t1) {
  double d = 0;
  for (int i = 1; i < cy->n; i++)
    if (cy->time_s[i] > t0 && cy->time_s[i] <= t1)
      d += 0.5 * (cy->speed_mps[i - 1] + cy->speed_mps[i]) * (cy->time_s[i] - cy->time_s[i - 1]);
  return d;
}

/* The battery's lumped temperature, as battery.c integrates it (the exact
 * solution of C dT/dt = q + hA (T_amb - T) over the step with the step's
 * mean loss q), from the step's battery loss (a mirror: the powertrain does
 * not expose its pack). */
static void battery_heat(proc_ctx *c, const hev_pt_step *o, double dt) {
  const hev_battery_params *b = &c->v.battery;
  if (!c->battery_thermal || !(dt > 0)) return;
  double C = b->thermal_mass_kg * b->cp_JpkgK, q = o->loss_J[HEV_LOSS_BATTERY] / dt;
  double T_inf = c->ambient_K + q / b->ha_WpK;
  c->battery_K = T_inf + (c->battery_K - T_inf) * exp(-dt * b->ha_WpK / C);
}

/* Heating: the cabin advanced over the step with what the heater can give
 * (with an engine, the coolant's share of the capacity, drawn from the
 * coolant this step). */
static void heat_cabin(proc_ctx *c, hev_phase *ph, double dt) {
  c->cabin_heat_W = 0.0;
  if (!c->heating || !(dt > 0)) return;
  double q_cool = c->heater_max_W * (c->has_engine ? hev_thermal_heater_share(&c->th) : 1.0);
  double ptc_avail = c->has_engine ? hev_thermal_ptc_avail_W(&c->model.p, c->th.engine_K) : 0.0;
  hev_cabin_step cs;
  hev_cabin_heat_advance(&c->cab, &c->cab_env, &c->cabin_K, dt, q_cool + ptc_avail, &cs);
  double ptc = c->has_engine ? hev_thermal_ptc_share_W(cs.heat_W, q_cool) : 0.0;
  if (c->has_engine) c->cabin_heat_W = cs.heat_W - ptc;
  c->ptc_run_J += ptc * dt;
  ph->ptc_heat_J += ptc * dt;
  c->heat_J += cs.heat_W * dt;
  c->heat_s += dt;
}

/* Heating without an engine: the electric heater's mean power over this
 * run (the powertrain takes one accessory power per run), from the cabin's
 * warm-up from its present temperature over the run's phases. */
static double heat_electric_W(const proc_ctx *c, double duration_s) {
  if (!c->heating || c->has_engine) return 0.0;
  hev_cabin_run run;
  hev_cabin_warmup(&c->cab, &c->cab_env, c->cabin_K, duration_s, 1.0, c->heater_max_W, &run);
  return run.compressor_mean_W / c->v.thermal.heater_cop;
}

/* A hybrid's catalyst heating (thermal.hybrid_catalyst_heating_s): while
 * the window lasts, every step the battery can drive alone is driven
 * electrically (the engine's retarded-spark work goes to the exhaust: no
 * torque for the wheels or the generator); the engine's fuel at the heating
 * speed is booked by step_thermal. A step the battery or the machines
 * cannot carry (or a powertrain without external control) takes the rules'
 * plan, and the engine gives power. */
static int cat_heat_choose(void *ctx, const hev_powertrain_ops *ops, void *pt, const hev_demand *d,
                           double soc, int engine_on, hev_control *u) {
  const proc_ctx *c = ctx;
  (void)soc, (void)engine_on;
  if (!(c->cat_heat_left_s > 0) || !ops->eval_control) return 1;
  *u = (hev_control){.engine_on = 0, .gear = 0, .u_W = 0.0};
  hev_control_eval ev;
  if (ops->eval_control(pt, d, u, &ev) != HEV_OK || !ev.feasible || !ev.batt_ok) return 1;
  return 0;
}

/* A conventional car's stop-start (control.stop_start) in the test
 * procedures, with its makers' conditions: when the car comes to rest the
 * engine stops only once it is at its operating temperature (the coolant at
 * the thermostat, within 1 K), and it keeps running, or starts again, while
 * the cabin climate runs (the A/C's belt compressor, the heater's coolant).
 * Mercedes-Benz owner's manuals (2015 GL- and M-Class): the engine is
 * switched off only if "the engine is at normal operating temperature" and
 * "the set temperature for the vehicle interior has been reached", and
 * started again if the interior temperature "deviates from the set range";
 * BMW (bmwusa.com, 2014 528i): "an engine at the ideal operating
 * temperature". Once stopped warm, the engine stays off to the stop's end. */
static int stop_start_hold(void *ctx, const hev_powertrain_ops *ops, void *pt, const hev_demand *d,
                           double soc, int engine_on, hev_control *u) {
  const proc_ctx *c = ctx;
  (void)ops, (void)pt, (void)d, (void)soc;
  int cold = c->model.p.engine_model && c->th.engine_K < c->model.p.thermostat_K - 1.0;
  *u = (hev_control){.engine_on = c->climate_W > 0 || (engine_on && cold), .gear = 0, .u_W = 0.0};
  return 0;
}

/* A hybrid heating its cabin below thermal.hybrid_heat_ambient_K holds the
 * engine on for heat while the cabin is below its set point and the coolant
 * below the heater core's full capacity (the Volt's "engine running due to
 * temperature"). */
static int heat_hold(const proc_ctx *c) {
  return c->heating && c->has_engine && c->heater_max_W > 0 &&
         c->ambient_K < c->model.p.hybrid_heat_ambient_K && c->cabin_K < c->cab.setpoint_K - 0.5 &&
         c->th.engine_K < HEV_THERMAL_HEATER_FULL_K;
}

/* The cold transmission's extra fuel over the step (thermal.gearbox_model):
 * the hot run's gearbox input speed, input power and loss at its gear. With
 * the engine driving it costs the engine's marginal fuel; a parallel
 * hybrid's gearbox driven electrically (engine off) takes the extra from the
 * pack: its input work (gb_off_J, heating the oil as well) is priced at the
 * phase's close at the fuel per input work of the phase's engine-driven
 * steps (gearbox_off_fuel_J). */
static double gearbox_cold_fuel_J(proc_ctx *c, const hev_pt_step *o, const hev_demand *d,
                                  double fuel_W) {
  const hev_gearbox_params *g = &c->v.gearbox;
  double dt = d->dt_s, loss_W = dt > 0 ? o->loss_J[HEV_LOSS_GEARBOX] / dt : 0.0, w_in = 0.0;
  if (o->gear >= 1 && o->gear <= g->n_ratios)
    w_in = fabs(d->wheel_omega_radps) * g->ratios[o->gear - 1] * g->final_drive;
  double p_out = o->wheel_force_N * d->v_mps, p_in = p_out > 0 ? p_out + loss_W : 0.0;
  double on_W = o->engine_on ? fuel_W : 0.0, heat_W = loss_W, extra_W = 0.0;
  if (c->has_battery) {
    extra_W = hev_thermal_gearbox_extra_W(&c->model, &c->th, w_in, p_in, g->efficiency);
    if (!(on_W > 0 && o->engine_omega_radps > 0)) c->gb_off_J += extra_W * dt, heat_W += extra_W;
  }
  double fuel_J = hev_thermal_gearbox_advance(&c->model, &c->th, dt, w_in, p_in, heat_W,
                                              g->efficiency, o->engine_omega_radps,
                                              o->engine_torque_Nm, on_W);
  if (fuel_J > 0) c->gb_on_J[0] += extra_W * dt, c->gb_on_J[1] += fuel_J;
  return fuel_J;
}


/* A charge-depleting test waits for the engine's first start before the
 * hybrids' cold-start stages (catalyst heating at the key-on, warm-up hold):
 * a plug-in depleting its charge drives electrically from a cold key-on (40
 * CFR 600.311-12(j)(4)(i): its all-electric range is "the distance the
 * vehicle drives before the engine starts"). 1 while still waiting; the
 * distance before the first start is kept. */
static int cd_waiting(proc_ctx *c, const hev_pt_step *o, const hev_demand *d) {
  if (!c->cd_wait_engine || c->engine_started) return 0;
  if (o->engine_on) {
    c->engine_started = 1;
    c->engine_start_m = c->driven_m;
    return 0;
  }
  c->driven_m += d->v_mps * d->dt_s;
  return 1;
}

static void step_thermal(proc_ctx *c, hev_sim *sim, hev_phase *ph) {
  const hev_pt_step *o = hev_sim_last_step(sim);
  const hev_demand *d = hev_sim_last_demand(sim);
  hev_thermal_step ts;
  double fuel_W = d->dt_s > 0 ? o->fuel_J / d->dt_s : 0.0, idle_J = 0.0;
  int cat_heat = c->cat_heat_left_s > 0, wait = cd_waiting(c, o, d);
  heat_cabin(c, ph, d->dt_s);
  if (wait) { /* engine off, cooling; the light-off fuel waits for the start too */
    double cat_left_J = c->th.catalyst_left_J;
    hev_thermal_advance(&c->model, &c->th, d->dt_s, 0, 0.0, 0.0, 0.0, c->cabin_heat_W, &ts);
    c->th.catalyst_left_J = cat_left_J, ts.catalyst_fuel_J = 0.0;
  } else if (cat_heat && c->has_battery && !o->engine_on) {
    hev_thermal_idle_at(&c->model, &c->th, d->dt_s, c->model.p.hybrid_cat_heat_radps, c->cabin_heat_W,
                        &idle_J, &ts);
    ph->catalyst_heating_s += d->dt_s;
  } else if (c->has_battery && !o->engine_on && c->th.engine_K < c->model.p.hybrid_warmup_K)
    hev_thermal_idle(&c->model, &c->th, d->dt_s, c->cabin_heat_W, &idle_J, &ts);
  else if (c->has_battery && !o->engine_on && heat_hold(c)) {
    hev_thermal_idle(&c->model, &c->th, d->dt_s, c->cabin_heat_W, &idle_J, &ts);
    ph->heat_hold_s += d->dt_s;
  } else
    hev_thermal_advance(&c->model, &c->th, d->dt_s, o->engine_on, o->engine_omega_radps,
                        o->engine_torque_Nm, fuel_W, c->cabin_heat_W, &ts);
  if (cat_heat && o->engine_on) ph->catalyst_heating_power_s += d->dt_s;
  if (cat_heat) c->cat_heat_left_s -= d->dt_s;
  ph->warmup_idle_fuel_J += idle_J;
  ph->friction_fuel_J += ts.friction_fuel_J;
  if (c->gearbox_cold) ph->gearbox_fuel_J += gearbox_cold_fuel_J(c, o, d, fuel_W);
  ph->catalyst_fuel_J += ts.catalyst_fuel_J;
  ph->climate_J += (c->climate_W + c->heat_elec_W + c->ptc_elec_W) * d->dt_s;
  ph->ptc_J += c->ptc_elec_W * d->dt_s;
  if (o->soc < c->soc_min) c->soc_min = o->soc;
  if (o->soc > c->soc_max) c->soc_max = o->soc;
  battery_heat(c, o, d->dt_s);
}

static void phase_open(proc_ctx *c, hev_sim *sim, hev_phase *ph, const char *name, double t0,
                       double t1, hev_summary *start, double *soc_start) {
  memset(ph, 0, sizeof *ph);
  snprintf(ph->name, sizeof ph->name, "%s", name);
  ph->t_start_s = t0;
  ph->t_end_s = t1;
  ph->engine_K_start = c->th.engine_K;
  ph->gearbox_K_start = c->gearbox_cold ? c->th.gearbox_K : (double)NAN;
  c->gb_on_J[0] = c->gb_on_J[1] = c->gb_off_J = 0.0;
  ph->battery_K_start = c->battery_K;
  hev_sim_summary(sim, start);
  *soc_start = start->steps ? start->soc_final : c->soc;
  if (!start->steps) *soc_start = c->soc;
  c->soc_min = c->soc_max = *soc_start;
}

static void trace_point(proc_ctx *c, double t, double v, double soc) {
  hev_proc_trace *tr = c->trace;
  if (tr->n == tr->cap) {
    int cap = tr->cap ? 2 * tr->cap : 4096;
    double **a[5] = {&tr->t_s, &tr->speed_mps, &tr->engine_C, &tr->battery_C, &tr->soc};
    for (int i = 0; i < 5; i++) {
      double *p = realloc(*a[i], (size_t)cap * sizeof *p);
      if (!p) {
        c->trace_failed = 1;
        return;
      }
      *a[i] = p;
    }
    tr->cap = cap;
  }
  int k = tr->n++;
  tr->t_s[k] = c->t_test_s + t;
  tr->speed_mps[k] = v;
  tr->engine_C[k] = c->th.engine_K - 273.15;
  tr->battery_C[k] = c->battery_K - 273.15;
  tr->soc[k] = soc;
}

static void trace_bound(proc_ctx *c, double t, const char *name) {
  hev_proc_trace *tr = c->trace;
  if (!tr || tr->nbound >= 16) return;
  tr->bound_s[tr->nbound] = c->t_test_s + t;
  snprintf(tr->bound_name[tr->nbound++], sizeof tr->bound_name[0], "%s", name);
}

void hev_proc_trace_free(hev_proc_trace *tr) {
  if (!tr) return;
  free(tr->t_s), free(tr->speed_mps), free(tr->engine_C), free(tr->battery_C), free(tr->soc);
  memset(tr, 0, sizeof *tr);
}

static int segment_pass(proc_ctx *c, const hev_cycle *cy, int nph, const double *t_split,
                        const char *const *names, hev_phase *out, hev_err *e) {
  hev_vehicle_params *v = &c->v;
  double aux0 = v->aux.power_W;
  c->heat_elec_W = heat_electric_W(c, t_split[nph - 1] - cy->time_s[0]);
  v->aux.power_W += c->aux_extra_W + c->heat_elec_W + c->ptc_elec_W;
  if (c->battery_thermal) {
    v->battery.t_ambient_K = c->ambient_K;
    v->battery.t_init_K = c->battery_K;
  }
  hev_sim_options so = hev_sim_options_default();
  so.soc_initial = c->soc;
  hev_sim *sim;
  int rc = hev_sim_new(v, &so, &sim, e);
  v->aux.power_W = aux0;
  if (rc) return rc;
  rc = hev_sim_init(sim, cy);
  hev_thermal_key_on(&c->model, &c->th);
  c->cat_heat_left_s = c->has_battery && c->has_engine && !(c->cd_wait_engine && !c->engine_started)
                           ? hev_thermal_catalyst_heating_s(&c->model, &c->th)
                           : 0.0;
  c->cat_hook = (hev_control_hook){.choose = cat_heat_choose, .ctx = c};
  c->ss_hook = (hev_control_hook){.choose = stop_start_hold, .ctx = c};
  if (c->cat_heat_left_s > 0) hev_sim_set_control_hook(sim, &c->cat_hook);
  else if (!c->has_battery && c->has_engine && v->control.stop_start)
    hev_sim_set_control_hook(sim, &c->ss_hook);
  hev_summary start;
  double soc_start = c->soc, t_prev = cy->time_s[0], t_last = t_prev;
  int k = 0, idx = 0;
  c->stopped = 0;
  if (!rc) phase_open(c, sim, &out[0], names[0], t_prev, t_split[0], &start, &soc_start);
  while (!rc && (rc = hev_sim_step(sim)) == HEV_OK) {
    step_thermal(c, sim, &out[k]);
    const hev_demand *d = hev_sim_last_demand(sim);
    double t = t_last = d->t_s;
    if (c->trace && !c->trace_failed) trace_point(c, t, d->v1_mps, hev_sim_last_step(sim)->soc);
    idx++;
    if (c->stop_miss_mps > 0 && cy->speed_mps[idx] - d->v1_mps > c->stop_miss_mps) {
      phase_close(c, sim, &out[k], &start, soc_start, cycle_dist(cy, t_prev, t));
      c->soc = out[k].sum.soc_final;
      out[k].t_end_s = t;
      c->stopped = 1;
      trace_bound(c, t, out[k].name);
      k++;
      break;
    }
    if (t >= t_split[k] - 1e-9) {
      phase_close(c, sim, &out[k], &start, soc_start, cycle_dist(cy, t_prev, t_split[k]));
      c->soc = out[k].sum.soc_final;
      t_prev = t_split[k];
      trace_bound(c, t_prev, out[k].name);
      if (++k == nph) break;
      phase_open(c, sim, &out[k], names[k], t_prev, t_split[k], &start, &soc_start);
    }
  }
  c->nphases_done = k;
  c->t_test_s += t_last - cy->time_s[0];
  if (rc == HEV_DONE || rc == HEV_OK) rc = HEV_OK;
  if (rc) hev_error_set(e, rc, "%s", hev_sim_errmsg(sim));
  else if (k < nph && !c->stopped)
    rc = hev_error_set(e, HEV_EINVAL, "cycle '%s' ends before %.0f s", cy->name, t_split[k]);
  hev_sim_free(sim);
  return rc;
}

/* The PTC heater of an engine vehicle (thermal.ptc_heater_kW) runs while
 * the coolant is too cold, but the powertrain takes one accessory power per
 * run: the run is repeated until the mean electric power booked as its load
 * (x) and the mean heat the PTC gave step by step (g(x), heat = electricity)
 * agree within 1 W + 0.2 %: x = 0, then x = g(0), then the secant on
 * g(x) - x within [0, rating] (the PTC's own load warms the engine of a
 * conventional car, so g falls as x rises and plain substitution can
 * oscillate). Each pass starts from the state before the segment. */
#define PTC_PASSES_MAX 8
static int ptc_runs(const proc_ctx *c) {
  return c->heating && c->has_engine && c->model.p.ptc_heater_W > 0;
}

int proc_segment(proc_ctx *c, const hev_cycle *cy, int nph, const double *t_split,
                 const char *const *names, hev_phase *out, hev_err *e) {
  c->ptc_elec_W = c->ptc_run_J = 0.0;
  if (!ptc_runs(c)) return segment_pass(c, cy, nph, t_split, names, out, e);
  proc_ctx save = *c;
  int tn = c->trace ? c->trace->n : 0, tb = c->trace ? c->trace->nbound : 0;
  double x = 0.0, x_prev = 0.0, r_prev = 0.0, cap = c->model.p.ptc_heater_W;
  for (int pass = 1;; pass++) {
    c->ptc_elec_W = x;
    c->ptc_run_J = 0.0;
    int rc = segment_pass(c, cy, nph, t_split, names, out, e);
    if (rc) return rc;
    double dur = c->t_test_s - save.t_test_s, got = dur > 0 ? c->ptc_run_J / dur : 0.0;
    double res = got - x;
    if (fabs(res) <= 1.0 + 2e-3 * got || pass == PTC_PASSES_MAX) {
      c->ptc_passes = pass;
      c->ptc_passes_max = pass > save.ptc_passes_max ? pass : save.ptc_passes_max;
      c->ptc_mismatch_W = fmax(save.ptc_mismatch_W, fabs(res));
      return HEV_OK;
    }
    *c = save;
    if (c->trace) c->trace->n = tn, c->trace->nbound = tb;
    double next = got;
    if (pass > 1 && res != r_prev) next = x - res * (x - x_prev) / (res - r_prev);
    x_prev = x, r_prev = res;
    x = next < 0 ? 0 : next > cap ? cap : next;
  }
}

void proc_soak(proc_ctx *c, double t_s) {
  c->t_test_s += t_s;
  hev_thermal_soak(&c->model, &c->th, t_s);
  if (c->heating) c->cabin_K = hev_cabin_soak_K(&c->cab, &c->cab_env, c->cabin_K, t_s);
  if (c->battery_thermal) {
    const hev_battery_params *b = &c->v.battery;
    double tau = b->thermal_mass_kg * b->cp_JpkgK / b->ha_WpK;
    c->battery_K = c->ambient_K + (c->battery_K - c->ambient_K) * exp(-t_s / tau);
  }
}

int proc_ctx_init(proc_ctx *c, const hev_vehicle_params *v, double ambient_K, int thermal,
                  hev_err *e) {
  memset(c, 0, sizeof *c);
  c->v = *v;
  c->ambient_K = ambient_K;
  c->soc = v->battery.soc_init;
  c->soc_test = NAN;
  c->has_battery = v->present[HEV_SEC_BATTERY];
  c->has_engine = v->present[HEV_SEC_ENGINE];
  c->battery_thermal = c->has_battery && v->battery.thermal && v->battery.ha_WpK > 0;
  c->battery_K = c->battery_thermal ? ambient_K : (double)NAN;
  if (c->has_engine) {
    int rc = hev_engine_new(&v->engine, &c->engine, e);
    if (rc) return rc;
    hev_engine_fuel_properties(&v->engine, &c->lhv_Jpkg, &c->density_kgpL);
    c->density_kgpL *= HEV_M3_PER_L;
  }
  hev_thermal_params tp = v->thermal;
  if (!thermal) tp.engine_model = 0;
  hev_thermal_init(&c->model, &tp, c->engine);
  if (c->has_engine && c->has_battery && tp.engine_model && tp.hybrid_cat_heat_s > 0) {
    const hev_engine_params *ep = hev_engine_params_of(c->engine);
    double w = tp.hybrid_cat_heat_radps;
    if (w < ep->speed_idle_radps * (1 - 1e-9) || w > ep->speed_max_radps)
      return hev_error_set(e, HEV_EINVAL,
                           "thermal.hybrid_catalyst_heating_rpm: expected between the engine's idle "
                           "(%g rpm) and maximum speed (%g rpm), got %g rpm",
                           ep->speed_idle_radps / HEV_RADPS_PER_RPM, ep->speed_max_radps / HEV_RADPS_PER_RPM,
                           w / HEV_RADPS_PER_RPM);
  }
  if (tp.engine_model && tp.gearbox_model) {
    int t = v->gearbox.type;
    if ((c->has_battery && v->info.architecture != HEV_ARCH_PARALLEL) || !c->has_engine || (t != HEV_GEARBOX_MANUAL && t != HEV_GEARBOX_AUTOMATIC))
      return hev_error_set(e, HEV_EINVAL, "thermal.gearbox_model: expected a conventional or "
                           "parallel hybrid vehicle with a manual or automatic gearbox");
    c->gearbox_cold = 1;
  }
  if (tp.engine_model) hev_thermal_cold(&c->model, ambient_K, &c->th);
  else hev_thermal_hot(&c->model, ambient_K, &c->th);
  return HEV_OK;
}

void proc_ctx_free(proc_ctx *c) {
  hev_engine_free(c->engine);
  c->engine = NULL;
}
