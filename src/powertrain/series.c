/* Series hybrid (lecture part 5): engine -> generator -> DC bus (rectifier:
 * the generator's inverter efficiency) <- battery; bus -> inverter and
 * traction motor -> gearbox -> wheels. The engine runs on its optimal
 * operating line for the power the strategy (control_series.h) asks of the
 * engine-generator; regeneration through the traction motor as in bev.c. */
#include <math.h>
#include <stdlib.h>

#include "hevsim/battery.h"
#include "hevsim/control_series.h"
#include "hevsim/engine.h"
#include "hevsim/motor.h"
#include "hevsim/root.h"
#include "powertrain/bus_link.h"
#include "powertrain/driveline.h"
#include "powertrain/hybrid_util.h"

typedef struct series {
  hev_battery *batt;
  hev__bus bus; /* the battery to the machines, through dcdc: if given */
  hev_motor *mot, *gen;
  hev_engine *eng;
  hev_gearbox *gb;
  hev_control_params ctl;
  hev_series_control_params sc;
  double r_m, aux_W, start_J;
  double p_mech_max_W; /* most engine power the generator can absorb on the line */
  double eg_max_W;     /* bus power of the engine-generator at p_mech_max */
  double eg_set_W;     /* thermostat: bus power at the set engine power */
  double eg_zero_W;    /* bus power of the engine-generator at engine power 0 */
  /* The last bus power asked of the engine-generator and its point (the
     thermostat asks the same one step after step; eg_point is pure). */
  double memo_bus_W;
  hev_engine_op memo_eo;
  hev_motor_op memo_go;
  int engine_on;
  double on_time_s; /* load_follow: the engine has run this long (propelling) */
  double start_time_s, start_left_J; /* a start's energy is drawn over start_time_s */
  /* engine.inertia_kgm2 + generator.inertia_kgm2 on the set's one shaft;
     spin_J: the kinetic energy its rotor holds (spin_up) */
  double j_set, spin_J;
  /* power_cont_kW's thermal states (hev_motor_thermal_*): the traction motor's
     and the generator's; 0 W: no rating, nothing computed */
  double cont_m_W, tau_m_s, heat_m, cont_g_W, tau_g_s, heat_g;
  int cvt_cap; /* a rated motor behind a cvt: its envelope capped (cvt_cap_set) */
} series;

/* Engine-generator at engine power p on the optimal line: the bus power it
 * delivers (> 0), with the engine and generator points. */
static double eg_point(const series *s, double p, hev_engine_op *eo, hev_motor_op *go) {
  double w, t;
  hev_engine_optimal_point(s->eng, p, &w, &t);
  hev_engine_eval(s->eng, w, t, eo);
  hev_motor_eval(s->gen, w, -eo->torque_Nm, go);
  if (go->clipped) hev_engine_eval(s->eng, w, -go->torque_Nm, eo);
  return -go->elec_W;
}

static double eg_bus_W(const series *s, double p) {
  hev_engine_op eo;
  hev_motor_op go;
  return eg_point(s, p, &eo, &go);
}

/* Optimal-line torque at engine power p above what the generator holds there. */
static double hold_gap_fn(double p, void *v) {
  const series *s = v;
  double w, t;
  hev_engine_optimal_point(s->eng, p, &w, &t);
  return t + hev_motor_torque_min_Nm(s->gen, w);
}

/* Largest engine power whose optimal-line torque the generator can hold
 * (GSL's Brent, root.h; the bracket's lower end, where it holds). */
static double mech_max(const series *s) {
  double hi = hev_engine_power_max_W(s->eng), p, lo;
  if (hold_gap_fn(hi, (void *)s) <= 0) return hi;
  if (hev_root_brent(hold_gap_fn, (void *)s, 0.0, hi, 1e-15, &p, &lo, NULL) != HEV_OK) return 0.0;
  return lo;
}

/* Engine power giving bus power `target` (Illinois regula falsi). When the
 * answer is a point the search evaluated (|bus - target| < 1e-7), that
 * point is left in *eo, *go and *have set (eg_point is pure: evaluating it
 * again gives the same bits); else *have is 0 and *eo, *go are scratch. */
static double mech_for_bus(const series *s, double target, hev_engine_op *eo, hev_motor_op *go,
                           int *have) {
  double a = 0.0, b = s->p_mech_max_W, fa = s->eg_zero_W - target, fb = s->eg_max_W - target;
  *have = 0;
  if (fa >= 0.0) return a;
  if (fb <= 0.0) return b;
  int side = 0;
  for (int i = 0; i < 60 && b - a > 1e-6; i++) {
    double c = b - fb * (b - a) / (fb - fa), fc = eg_point(s, c, eo, go) - target;
    if (fabs(fc) < 1e-7) {
      *have = 1;
      return c;
    }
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

/* The engine-generator's point delivering bus power target (memo above;
 * the search's last point when it is the answer). */
static void eg_for_bus(series *s, double target, hev_engine_op *eo, hev_motor_op *go) {
  if (!(target == s->memo_bus_W)) {
    int have;
    double p = mech_for_bus(s, target, &s->memo_eo, &s->memo_go, &have);
    if (!have) eg_point(s, p, &s->memo_eo, &s->memo_go);
    s->memo_bus_W = target;
  }
  *eo = s->memo_eo;
  *go = s->memo_go;
}

static void series_destroy(void *p) {
  series *s = p;
  if (!s) return;
  hev__bus_free(&s->bus);
  hev_battery_free(s->batt);
  hev_motor_free(s->mot);
  hev_motor_free(s->gen);
  hev_engine_free(s->eng);
  hev_gearbox_free(s->gb);
  free(s);
}

static void set_points(series *s) {
  s->p_mech_max_W = mech_max(s);
  s->eg_max_W = eg_bus_W(s, s->p_mech_max_W);
  s->eg_zero_W = eg_bus_W(s, 0.0);
  s->memo_bus_W = NAN; /* matches no request */
  double p_set = s->sc.engine_power_W, w, t, b;
  if (p_set <= 0.0) hev_engine_best_point(s->eng, &w, &t, &b), p_set = w * t;
  if (p_set > s->p_mech_max_W) p_set = s->p_mech_max_W;
  s->eg_set_W = eg_bus_W(s, p_set);
}

static int series_create(const hev_vehicle_params *v, void **out, hev_err *e) {
  series *s = calloc(1, sizeof *s);
  if (!s) return hev_error_set(e, HEV_ENOMEM, "out of memory");
  int rc = hev_battery_new(&v->battery, &s->batt, e);
  if (!rc) rc = hev__bus_init(&s->bus, v, s->batt, e);
  if (!rc) rc = hev_motor_new(&v->motor, &s->mot, e);
  if (!rc) rc = hev_motor_new(&v->generator, &s->gen, e);
  if (!rc) rc = hev_engine_new(&v->engine, &s->eng, e);
  if (!rc) rc = hev_gearbox_new(&v->gearbox, &s->gb, e);
  if (rc) {
    series_destroy(s);
    return rc;
  }
  s->ctl = v->control;
  s->sc = v->series_control;
  if (s->sc.lockup_ratio > 0 && hev_gearbox_type_of(s->gb) == HEV_GEARBOX_CVT) {
    series_destroy(s);
    return hev_error_set(e, HEV_EINVAL, "series_control.lockup_ratio: the engine lock-up needs "
                         "a fixed reduction to the motor (gearbox.type fixed), not a cvt");
  }
  if (s->sc.lockup_ratio > 0 && (v->motor.power_cont_W > 0 || v->generator.power_cont_W > 0)) {
    series_destroy(s);
    return hev_error_set(e, HEV_EINVAL, "series_control.lockup_ratio: the engine lock-up is not "
                         "modelled with motor.power_cont_kW or generator.power_cont_kW (their "
                         "heating in the engine drive mode)");
  }
  s->r_m = v->body.wheel_radius_m;
  s->aux_W = v->aux.power_W;
  s->start_J = v->engine.start_energy_J;
  s->start_time_s = v->engine.start_time_s;
  s->j_set = v->engine.inertia_kgm2 + v->generator.inertia_kgm2;
  s->cont_m_W = v->motor.power_cont_W, s->tau_m_s = v->motor.thermal_tau_s;
  s->cont_g_W = v->generator.power_cont_W, s->tau_g_s = v->generator.thermal_tau_s;
  s->cvt_cap = s->cont_m_W > 0 && hev_gearbox_type_of(s->gb) == HEV_GEARBOX_CVT;
  set_points(s);
  *out = s;
  return HEV_OK;
}

static void series_reset(void *p, double soc) {
  series *s = p;
  hev_battery_reset(s->batt, soc);
  s->engine_on = 0;
  s->on_time_s = 0.0;
  s->start_left_J = 0.0;
  s->spin_J = 0.0;
  s->heat_m = s->heat_g = 0.0; /* from cold */
  if (s->cvt_cap) hev_motor_set_power_cap(s->mot, INFINITY);
}

/* A rated motor behind a cvt: the envelope itself is capped at what the
 * heating allows the step (hev_motor_set_power_cap), so the ratio control
 * and the cvt's most force (hev__cvt_motor_control/_most_force, which read
 * the envelope) choose within it. */
static void cvt_cap_set(const series *s, double dt) {
  if (s->cvt_cap)
    hev_motor_set_power_cap(s->mot, hev_motor_thermal_power_W(s->cont_m_W, s->tau_m_s, s->heat_m, dt));
}

/* ---- the continuous ratings (motor.power_cont_kW, generator.power_cont_kW:
 * the I^2 t heating of hev_motor_thermal_*, as bev.c and parallel.c) ---- */

/* The traction motor's torque magnitude its heating allows this step. */
static double motor_thermal_Nm(const series *s, double w_m, double dt) {
  if (!(s->cont_m_W > 0)) return INFINITY;
  double p = hev_motor_thermal_power_W(s->cont_m_W, s->tau_m_s, s->heat_m, dt);
  return w_m > 0 && isfinite(p) ? p / w_m : (double)INFINITY;
}

/* The most engine (= generator shaft) power the generator's heating allows
 * this step, within what it can absorb on the optimal line; *bus_W: the
 * set's bus power there. */
static double gen_cap_W(const series *s, double dt, double *bus_W) {
  *bus_W = s->eg_max_W;
  if (!(s->cont_g_W > 0)) return s->p_mech_max_W;
  double p = hev_motor_thermal_power_W(s->cont_g_W, s->tau_g_s, s->heat_g, dt);
  if (!(p < s->p_mech_max_W)) return s->p_mech_max_W;
  *bus_W = eg_bus_W(s, p);
  return p;
}

/* The engine-generator set's inertia (engine + generator J on one shaft):
 * its kinetic energy J w^2 / 2 at this step's speed, from what the rotor
 * held after the last step, is delivered by the engine as torque within its
 * full load (a rise) or given to the generator by the engine's torque
 * falling as far as 0 (a fall: the generator slows the set); what does not
 * fit waits for the next steps. The rotor's energy is kinetic (rotor_J);
 * when the engine stops, what it holds goes to the engine's friction.
 * Returns the energy put into the rotor (J, < 0 given back) and moves *eo
 * to the engine's point with it; *lost_J: what a stop lost. */
static double spin_up(series *s, int on, hev_engine_op *eo, double dt, double *lost_J) {
  double w = on ? eo->omega_radps : 0.0;
  *lost_J = 0.0;
  if (!(w > 0) || !(dt > 0)) {
    *lost_J = s->spin_J;
    s->spin_J = 0.0; /* here: the energy the rotor holds */
    return -*lost_J;
  }
  double t = (0.5 * s->j_set * w * w - s->spin_J) / (w * dt);
  double room = hev_engine_torque_max_Nm(s->eng, w) - eo->torque_Nm;
  t = t > room ? (room > 0 ? room : 0.0) : t < -eo->torque_Nm ? -eo->torque_Nm : t;
  if (t == 0.0) return 0.0;
  hev_engine_eval(s->eng, w, eo->torque_Nm + t, eo);
  s->spin_J += t * w * dt;
  return t * w * dt;
}

/* Start energy drawn this step if the engine runs after it: a new start's
 * first share, or what is left of one under way (hybrid_util.h). */
static double start_draw_J(const series *s, int on, double dt) {
  if (!on) return 0.0;
  return hev__start_draw_J(s->engine_on ? s->start_left_J : s->start_J, s->start_J,
                           s->start_time_s, dt);
}

/* After a step: what a start still has to crank. */
static void start_advance(series *s, int on, double drawn_J) {
  s->start_left_J = on ? (s->engine_on ? s->start_left_J : s->start_J) - drawn_J : 0.0;
}

/* Motor envelope, limited by what battery + engine-generator can supply
 * (a start's energy comes from the battery in the same step). */
static double series_max_force(void *p, const hev_demand *d) {
  series *s = p;
  double w_out = d->wheel_omega_radps, w_m = w_out * hev_gearbox_ratio(s->gb, 1);
  double pdis, pchg;
  hev__bus_limits(&s->bus, d->dt_s, &pdis, &pchg);
  double eg_W = s->eg_max_W;
  if (s->cont_g_W > 0) gen_cap_W(s, d->dt_s, &eg_W);
  double avail = pdis + eg_W - s->aux_W - start_draw_J(s, !d->sustained, d->dt_s) / d->dt_s;
  cvt_cap_set(s, d->dt_s);
  if (hev_gearbox_type_of(s->gb) == HEV_GEARBOX_CVT)
    return hev__cvt_motor_most_force(s->gb, s->mot, d, avail) / s->r_m;
  double t_m = hev__motor_capped_torque_Nm(s->mot, w_m, avail);
  if (s->cont_m_W > 0) t_m = fmin(t_m, motor_thermal_Nm(s, w_m, d->dt_s));
  return hev__gear_output_torque_Nm(s->gb, 1, t_m, w_out) / s->r_m;
}

/* Traction motor torque and gearbox output/loss for the demand. */
static double traction(const series *s, const hev_demand *d, double w_m, double pchg,
                       double *t_out, double *gear_loss_W) {
  return hev__electric_traction_Nm(s->mot, s->gb, 1, &s->ctl, d, w_m, s->aux_W, pchg, t_out,
                                   gear_loss_W);
}

/* Mode of a step. The battery's share is "none" (engine alone, SERIES) when
 * |P_batt| is within MODE_REL_TOL of the bus power level (motor + generator
 * + accessories): the engine-generator's bus power is solved for to ~1e-7 W,
 * so under max-SOC control an exact zero is round-off either side. A share
 * of 1e-4 (1 W in 10 kW) is below anything that matters to energy use. */
#define MODE_REL_TOL 1e-4

static int mode_of(const hev_demand *d, const hev_pt_step *o, double t_m, double level_W) {
  if (d->v_mps == 0.0) return o->engine_on ? HEV_MODE_CHARGE : HEV_MODE_STOP;
  if (d->force_N <= 0.0) return t_m < 0.0 ? HEV_MODE_REGEN : HEV_MODE_BRAKE;
  if (!o->engine_on) return HEV_MODE_ELECTRIC;
  double tol = MODE_REL_TOL * level_W;
  return o->batt_power_W > tol ? HEV_MODE_HYBRID : o->batt_power_W < -tol ? HEV_MODE_CHARGE
                                                                          : HEV_MODE_SERIES;
}

/* A locked step: the engine drives the wheels (ENGINE), the generator on
 * its shaft charging (CHARGE) or assisting (HYBRID). */
static int lockup_mode(const hev_pt_step *o, double level_W) {
  double tol = MODE_REL_TOL * level_W;
  return o->batt_power_W > tol ? HEV_MODE_HYBRID : o->batt_power_W < -tol ? HEV_MODE_CHARGE
                                                                          : HEV_MODE_ENGINE;
}

static void book(const hev__bus *bus, const hev_demand *d, const hev_engine_op *eo,
                 const hev_motor_op *go, const hev_motor_op *mo, const hev_battery_out *bo,
                 double start_J, hev_pt_step *o) {
  double dt = d->dt_s;
  o->fuel_kg = eo->fuel_kgps * dt;
  o->fuel_J = eo->fuel_W * dt;
  double bus_W = hev__bus_book(bus, bo, dt, o);
  o->loss_J[HEV_LOSS_BRAKES] = o->brake_force_N * d->v_mps * dt;
  o->loss_J[HEV_LOSS_ENGINE] = eo->loss_W * dt + start_J;
  o->loss_J[HEV_LOSS_GENERATOR] = go->loss_W * dt;
  o->loss_J[HEV_LOSS_MOTOR] = mo->loss_W * dt;
  o->loss_J[HEV_LOSS_INVERTER] = (mo->inverter_loss_W + go->inverter_loss_W) * dt;
  o->loss_J[HEV_LOSS_AUX] = bus_W * dt - (mo->elec_W + go->elec_W) * dt - start_J;
  o->engine_omega_radps = eo->omega_radps;
  o->engine_torque_Nm = eo->torque_Nm;
  o->gen_omega_radps = go->omega_radps;
  o->gen_torque_Nm = go->torque_Nm;
  o->motor_omega_radps = mo->omega_radps;
  o->motor_torque_Nm = mo->torque_Nm;
}

/* ---- external control (powertrain.h: hev_control): u_W is the engine's
 * brake power on its optimal line, the battery supplies the rest of the bus
 * demand. Braking and standing: engine off, the rule's regeneration. ---- */

extern const hev_powertrain_ops hev_pt_series;

static int is_traction(const hev_demand *d) { return d->v_mps > 0.0 && d->force_N > 0.0; }

/* Engine-generator of control u (off: zero points); 1 if within the engine's
 * and the generator's envelopes. Returns the engine state after the step in *on. */
static int control_eg(const series *s, const hev_demand *d, const hev_control *u, int *on,
                      hev_engine_op *eo, hev_motor_op *go) {
  *eo = (hev_engine_op){0}, *go = (hev_motor_op){0};
  *on = is_traction(d) && u->engine_on;
  if (!*on) return 1;
  double p = u->u_W;
  if (!(p >= 0.0 && p <= s->p_mech_max_W * (1 + 1e-9))) return 0;
  eg_point(s, p > s->p_mech_max_W ? s->p_mech_max_W : p, eo, go);
  return !eo->clipped && !go->clipped;
}

static int series_eval(void *p, const hev_demand *d, const hev_control *u, hev_control_eval *out) {
  series *s = p;
  *out = (hev_control_eval){0};
  if (u->gear < 0 || u->gear > 1) return HEV_EINVAL;
  double dt = d->dt_s, pdis, pchg, t_out, gear_loss_W;
  hev__bus_limits(&s->bus, dt, &pdis, &pchg);
  double w_m = d->wheel_omega_radps * hev_gearbox_ratio(s->gb, 1);
  /* Regeneration within the share and the motor's envelope only: the
   * battery's charge limit depends on the SOC, which DP's candidates must
   * not (it clamps the charge itself, the flag `clamp`); step() clips it. */
  double t_m = traction(s, d, w_m, HUGE_VAL, &t_out, &gear_loss_W);
  hev_motor_op mo, go;
  hev_engine_op eo;
  int mot_ok = hev_motor_eval(s->mot, w_m, t_m, &mo) == HEV_OK, on;
  out->feasible = control_eg(s, d, u, &on, &eo, &go) && mot_ok;
  out->traction = is_traction(d);
  out->engine_on = on;
  out->fuel_kg = eo.fuel_kgps * dt;
  out->fuel_W = eo.fuel_W;
  out->batt_W = mo.elec_W + go.elec_W + s->aux_W;
  out->start_W = on ? hev__start_draw_J(s->start_J, s->start_J, s->start_time_s, dt) / dt : 0.0;
  double b = out->batt_W + (s->engine_on ? start_draw_J(s, on, dt) / dt : out->start_W);
  out->batt_ok = b <= pdis && (!out->traction || b >= -pchg);
  hev__bus_eval_terminal(&s->bus, &out->batt_W, &out->start_W);
  return HEV_OK;
}

static int series_control_range(void *p, const hev_demand *d, int gear, double *u_max_W) {
  series *s = p;
  (void)d;
  if (gear == 1 && u_max_W) *u_max_W = s->p_mech_max_W;
  return 1;
}

/* The hook's control for this step; 0: none or infeasible (the rules). The
 * hooks (DP, ECMS) plan on the generator's peak envelope: a control beyond
 * what its heating allows this step (p_cap_W) leaves the step to the rules. */
static int external(series *s, const hev_demand *d, double p_cap_W, int *on, hev_engine_op *eo,
                    hev_motor_op *go) {
  hev_control u;
  if (!d->hook || d->hook->choose(d->hook->ctx, &hev_pt_series, s, d, hev_battery_soc(s->batt),
                                  s->engine_on, &u))
    return 0;
  if (u.gear < 0 || u.gear > 1) return 0;
  if (u.engine_on && is_traction(d) && u.u_W > p_cap_W * (1 + 1e-9)) return 0;
  return control_eg(s, d, &u, on, eo, go);
}

/* The traction motor's regeneration within its heating (the rest goes to
 * the friction brakes). */
static double regen_thermal(const series *s, const hev_demand *d, double w_m, double t_m,
                            double *t_out, double *gear_loss_W) {
  double th = motor_thermal_Nm(s, w_m, d->dt_s), w_out = d->wheel_omega_radps;
  if (!(t_m < -th)) return t_m;
  *t_out = hev__gear_output_torque_Nm(s->gb, 1, -th, w_out);
  hev_gearbox_input_torque_Nm(s->gb, 1, *t_out, w_out, gear_loss_W);
  return -th;
}


/* ---- engine lock-up (series_control.lockup_*: Honda i-MMD engine drive) ----
 * The clutch couples the engine to the wheels at lockup_ratio; the traction
 * motor turns with no torque beyond its reduction's drag, the generator
 * stays on the engine shaft. For the same battery power as the series point
 * the rule chose (the generator on the shaft charging with what the series
 * set would have sent the bus beyond the motor's need, or assisting), the
 * engine gives the wheels' torque through the lock-up train
 * (lockup_efficiency) plus the generator's. The clutch closes when that
 * burns less fuel than the series point (the engine's efficient band at
 * the locked speed, judged against generator, motor and inverter losses of
 * the series path). Refused (0: the step stays series) below the speed,
 * outside the engine's speed range, above lockup_load_max of its full-load
 * torque (hybrid drive accelerates), when the generator cannot reach the
 * battery power, or when it burns more. */
typedef struct lockup_out {
  hev_engine_op eo;
  hev_motor_op go, mo;
  double t_m, gear_loss_W; /* motor torque, both gear trains' loss */
} lockup_out;

static int lockup(const series *s, const hev_demand *d, double motor_W, double eg_W,
                  double fuel_series_W, lockup_out *x) {
  const hev_series_control_params *c = &s->sc;
  double w_out = d->wheel_omega_radps, w_e = w_out * c->lockup_ratio;
  const hev_engine_params *ep = hev_engine_params_of(s->eng);
  if (!(d->v_mps >= c->lockup_speed_min_mps) || !(d->force_N > 0) ||
      w_e < ep->speed_idle_radps || w_e > ep->speed_max_radps)
    return 0;
  double w_m = w_out * hev_gearbox_ratio(s->gb, 1), loss_m;
  x->t_m = hev_gearbox_input_torque_Nm(s->gb, 1, 0.0, w_out, &loss_m); /* the reduction's drag */
  if (hev_motor_eval(s->mot, w_m, x->t_m, &x->mo) != HEV_OK) return 0;
  double g_W = motor_W - eg_W - x->mo.elec_W; /* the series step's battery power */
  if (hev_motor_eval(s->gen, w_e, hev_motor_torque_for_elec_W(s->gen, w_e, g_W), &x->go) != HEV_OK ||
      fabs(x->go.elec_W - g_W) > 1e-6 * (fabs(g_W) + 1e3))
    return 0;
  double t_wheels = d->wheel_torque_Nm / (c->lockup_ratio * c->lockup_efficiency);
  double t_e = t_wheels - x->go.torque_Nm;
  if (!(t_e > 0) || !(t_e <= c->lockup_load_max * hev_engine_torque_max_Nm(s->eng, w_e)))
    return 0;
  if (hev_engine_eval(s->eng, w_e, t_e, &x->eo) != HEV_OK || x->eo.clipped ||
      !(x->eo.fuel_W < fuel_series_W))
    return 0;
  x->gear_loss_W = loss_m + t_wheels * w_e * (1 - c->lockup_efficiency);
  return 1;
}

static int series_step(void *p, const hev_demand *d, hev_pt_step *o) {
  series *s = p;
  hev__step_clear(o);
  double dt = d->dt_s, pdis, pchg, t_out, gear_loss_W;
  hev__bus_limits(&s->bus, dt, &pdis, &pchg);
  cvt_cap_set(s, dt);
  hev__cvt_motor_control(s->gb, s->mot, &s->ctl, d, s->aux_W,
                         pdis + s->eg_max_W - s->aux_W - start_draw_J(s, 1, dt) / dt,
                         pchg);
  double w_m = d->wheel_omega_radps * hev_gearbox_ratio(s->gb, 1);
  double t_m = traction(s, d, w_m, pchg, &t_out, &gear_loss_W);
  if (s->cont_m_W > 0 && t_m < 0.0) t_m = regen_thermal(s, d, w_m, t_m, &t_out, &gear_loss_W);
  hev_motor_op mo, go = {0};
  int clip = hev_motor_eval(s->mot, w_m, t_m, &mo) != HEV_OK;
  hev_engine_op eo = {0};
  int on;
  double eg_cap_W = s->eg_max_W, p_cap_W = s->cont_g_W > 0 ? gen_cap_W(s, dt, &eg_cap_W)
                                                           : s->p_mech_max_W;
  int locked = 0;
  if (!external(s, d, p_cap_W, &on, &eo, &go)) {
    hev_series_state st = {.engine_on = s->engine_on, .soc = hev_battery_soc(s->batt),
                           .bus_demand_W = mo.elec_W + s->aux_W, .batt_dis_W = pdis,
                           .batt_chg_W = pchg, .eg_max_W = eg_cap_W,
                           .eg_set_W = s->eg_set_W < eg_cap_W ? s->eg_set_W : eg_cap_W,
                           .v_mps = d->v_mps, .on_time_s = s->on_time_s};
    double eg_W;
    hev_series_control(&s->sc, &st, &on, &eg_W);
    eo = (hev_engine_op){0}, go = (hev_motor_op){0};
    if (on && s->cont_g_W > 0 && eg_W >= eg_cap_W) eg_point(s, p_cap_W, &eo, &go);
    else if (on) eg_for_bus(s, eg_W, &eo, &go);
    lockup_out x;
    if (on && s->sc.lockup_ratio > 0 && lockup(s, d, mo.elec_W, -go.elec_W, eo.fuel_W, &x)) {
      locked = 1;
      eo = x.eo, go = x.go, mo = x.mo, t_m = x.t_m, gear_loss_W = x.gear_loss_W;
      clip = 0;
    }
  }
  s->on_time_s = on && is_traction(d) ? (s->engine_on ? s->on_time_s + dt : dt)
                 : on ? s->on_time_s : 0.0;
  o->engine_start = on && !s->engine_on;
  double lost_J = 0.0, rotor_J = s->j_set > 0 ? spin_up(s, on, &eo, dt, &lost_J) : 0.0;
  double start_J = start_draw_J(s, on, dt);
  start_advance(s, on, start_J);
  s->engine_on = on;
  hev_battery_out bo;
  double bus_W = hev__snap_power_W(mo.elec_W + go.elec_W + s->aux_W + start_J / dt, pdis, pchg);
  clip |= hev__bus_step_power(&s->bus, bus_W, dt, &bo, NULL) != HEV_OK;
  o->wheel_force_N = t_out / s->r_m;
  o->brake_force_N = o->wheel_force_N - d->force_N;
  o->loss_J[HEV_LOSS_GEARBOX] = gear_loss_W * dt;
  book(&s->bus, d, &eo, &go, &mo, &bo, start_J, o);
  o->loss_J[HEV_LOSS_ENGINE] += lost_J; /* a stopping set's energy */
  o->rotor_J = rotor_J;
  o->engine_on = on;
  o->gear = 1;
  o->clipped = clip || eo.clipped;
  o->mode = mode_of(d, o, t_m, fabs(mo.elec_W) + fabs(go.elec_W) + fabs(s->aux_W));
  if (locked) o->mode = lockup_mode(o, fabs(mo.elec_W) + fabs(go.elec_W) + fabs(s->aux_W));
  if (s->cont_m_W > 0) s->heat_m = hev_motor_thermal_heat(s->cont_m_W, s->tau_m_s, s->heat_m, mo.mech_W, dt);
  if (s->cont_g_W > 0) s->heat_g = hev_motor_thermal_heat(s->cont_g_W, s->tau_g_s, s->heat_g, go.mech_W, dt);
  return HEV_OK;
}

const hev_powertrain_ops hev_pt_series = {
    .name = "series",
    .create = series_create,
    .destroy = series_destroy,
    .reset = series_reset,
    .max_force_N = series_max_force,
    .step = series_step,
    .eval_control = series_eval,
    .control_range = series_control_range,
};
