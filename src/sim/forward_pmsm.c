/* The forward engine's PMSM drive: the machine between the driver's pedal
 * and the wheels (references by id = 0 / MTPA and field weakening, the PI
 * current loop's right-hand side or its steady state, the outputs). */
#include <math.h>

#include "powertrain/driveline.h"
#include "sim/forward_internal.h"

/* Wheel torque of the PMSM's T_e (N m, through the gearbox's efficiency). */
double hev__fwd_pmsm_wheel_torque_Nm(const hev_forward *f, const double y[]) {
  const pmsm_drive *m = &f->pm;
  double te = hev_pmsm_torque_Nm(&m->p, y[Y_ID], y[Y_IQ]);
  return te * (te >= 0 ? m->kpos : m->kneg);
}

/* Wheel force of the PMSM (N) and its state derivatives, at the shaft speed
 * of the driven wheels. */
double hev__fwd_pmsm_rhs(const hev_forward *f, const double y[], double dy[]) {
  const pmsm_drive *m = &f->pm;
  double wm = m->G * hev__fwd_wheel_omega(f, y), vd, vq;
  if (m->averaged) { /* no current states: the loop's steady state at this speed */
    double id, iq;
    hev_pmsm_current_ss(&m->p, m->idr_A, m->iqr_A, wm, m->vmax_V, &id, &iq);
    double te = hev_pmsm_torque_Nm(&m->p, id, iq);
    return te * (te >= 0 ? m->kpos : m->kneg) / f->r_m;
  }
  hev_pmsm_pi pi = m->pi;
  pi.xd_V = y[Y_XD];
  pi.xq_V = y[Y_XQ];
  hev_pmsm_pi_output(&pi, &m->p, m->idr_A, m->iqr_A, y[Y_ID], y[Y_IQ], wm, m->vmax_V, &vd, &vq,
                     &dy[Y_XD], &dy[Y_XQ]);
  double te = hev_pmsm_deriv(&m->p, y[Y_ID], y[Y_IQ], vd, vq, wm, &dy[Y_ID], &dy[Y_IQ]);
  return te * (te >= 0 ? m->kpos : m->kneg) / f->r_m;
}

void hev__fwd_pmsm_cf_start(hev_forward *f, double t0_s) {
  pmsm_drive *m = &f->pm;
  hev_pmsm_pi pi = m->pi;
  pi.xd_V = f->y[Y_XD];
  pi.xq_V = f->y[Y_XQ];
  hev_pmsm_loop_init(&m->cf, &m->p, &pi, m->idr_A, m->iqr_A, f->y[Y_ID], f->y[Y_IQ]);
  m->cf_t0_s = t0_s;
  m->cf_on = 1;
  m->cf_sat = 0;
}

/* The dynamic loop's wheel force (hev__fwd_pmsm_rhs) with the currents and
 * integrators of the closed form; the PI's output only says whether the
 * closed form holds here. */
double hev__fwd_pmsm_cf_force(hev_forward *f, double t_s, const double y[]) {
  pmsm_drive *m = &f->pm;
  double wm = m->G * hev__fwd_wheel_omega(f, y), id, iq, vd, vq, dxd, dxq;
  hev_pmsm_pi pi = m->pi;
  hev_pmsm_loop_at(&m->cf, t_s - m->cf_t0_s, &id, &iq, &pi.xd_V, &pi.xq_V);
  m->cf_sat |= hev_pmsm_pi_output(&pi, &m->p, m->idr_A, m->iqr_A, id, iq, wm, m->vmax_V, &vd, &vq,
                                  &dxd, &dxq);
  double te = hev_pmsm_torque_Nm(&m->p, id, iq);
  return te * (te >= 0 ? m->kpos : m->kneg) / f->r_m;
}

int hev__fwd_pmsm_saturated(const hev_forward *f) {
  const pmsm_drive *m = &f->pm;
  double wm = m->G * hev__fwd_wheel_omega(f, f->y), vd, vq, dxd, dxq;
  hev_pmsm_pi pi = m->pi;
  pi.xd_V = f->y[Y_XD];
  pi.xq_V = f->y[Y_XQ];
  return hev_pmsm_pi_output(&pi, &m->p, m->idr_A, m->iqr_A, f->y[Y_ID], f->y[Y_IQ], wm, m->vmax_V,
                            &vd, &vq, &dxd, &dxq);
}

void hev__fwd_pmsm_cf_end(hev_forward *f, double t_s) {
  pmsm_drive *m = &f->pm;
  hev_pmsm_loop_at(&m->cf, t_s - m->cf_t0_s, &f->y[Y_ID], &f->y[Y_IQ], &f->y[Y_XD], &f->y[Y_XQ]);
  m->cf_on = 0;
}

/* The machine, its PI gains, the gearbox and the rotor's inertia. */
int hev__fwd_pmsm_setup(hev_forward *f, hev_err *e) {
  pmsm_drive *m = &f->pm;
  m->p = f->v.present[HEV_SEC_PMSM] ? f->v.pmsm : hev_pmsm_params_default();
  int rc = hev_pmsm_params_check(&m->p, e);
  if (!rc) rc = hev_gearbox_new(&f->v.gearbox, &m->gb, e);
  if (rc) return rc;
  hev_pmsm_pi_init(&m->pi, &m->p, f->opt.current_bandwidth_radps);
  m->averaged = m->p.current_loop == HEV_PMSM_LOOP_AVERAGED;
  m->analytic = m->p.current_loop == HEV_PMSM_LOOP_ANALYTIC;
  m->G = hev_gearbox_ratio(m->gb, 1);
  /* The rotor turns with the wheels: its inertia adds J G^2 / r^2 (already
     in the road's m_eff when motor.inertia_kgm2 gives the same rotor). */
  if (!(hev_vehicle_rotor_mass_kg(&f->v) > 0))
    f->m_ode_kg += m->p.inertia_kgm2 * m->G * m->G / (f->r_m * f->r_m);
  return HEV_OK;
}

static double bus_voltage(const hev_forward *f) {
  if (f->out.bus_V > 0) return f->out.bus_V;
  return f->batt0 ? hev_battery_ocv_V(f->batt0) : 0.0;
}

/* PMSM: gearbox factors, voltage limit and (env) the envelope at the step's start. */
double hev__fwd_pmsm_prepare(hev_forward *f, int env, double *t_env_neg) {
  pmsm_drive *m = &f->pm;
  double w_out = hev__fwd_wheel_omega(f, f->y), wm = m->G * w_out;
  /* The gearbox's loss direction is the power's: a driven axle at rest
     turning backwards by round-off (slip model, -1e-10 rad/s) must not make
     a motoring torque gain through the gearbox (6 / 0.95 instead of
     6 x 0.95 on the erickshaw's launch: 11 % more wheel torque than the
     powertrain's step could book). */
  double w_fwd = w_out > 0 ? w_out : 0.0;
  m->kpos = hev__gear_output_torque_Nm(m->gb, 1, 1.0, w_fwd);
  m->kneg = -hev__gear_output_torque_Nm(m->gb, 1, -1.0, w_fwd);
  m->vdc_V = bus_voltage(f);
  m->vmax_V = m->p.voltage_factor * m->vdc_V;
  m->vplan_V = (1.0 - f->opt.voltage_margin) * m->vdc_V;
  *t_env_neg = NAN; /* pmsm_env_neg when the pedal brakes */
  m->env[0].sign = m->env[1].sign = 0;
  if (!env) return 0.0;
  hev_pmsm_envelope(&m->p, wm, m->vplan_V, 1, &m->env[0]);
  return hev_pmsm_env_torque_Nm(&m->env[0], NULL, NULL);
}

/* The envelope of a sign at the speed now and the planned voltage: the one
 * pmsm_prepare found when it is for the same point (the searches cost most
 * of an averaged run), else a new search. */
static const hev_pmsm_env *pmsm_env(hev_forward *f, int sign) {
  pmsm_drive *m = &f->pm;
  double wm = m->G * hev__fwd_wheel_omega(f, f->y);
  hev_pmsm_env *env = &m->env[sign < 0];
  if (env->sign != (sign < 0 ? -1 : 1) || env->w_m_radps != wm || env->v_dc_V != m->vplan_V)
    hev_pmsm_envelope(&m->p, wm, m->vplan_V, sign, env);
  return env;
}

/* Braking envelope (> 0, N m at the motor) at the step's start. */
static double pmsm_env_neg(hev_forward *f) {
  return -hev_pmsm_env_torque_Nm(pmsm_env(f, -1), NULL, NULL);
}

/* Torque reference -> current references (id = 0 / MTPA, field weakening). */
static void pmsm_reference(hev_forward *f, double t_ref) {
  pmsm_drive *m = &f->pm;
  hev_pmsm_op op;
  int rc = isfinite(t_ref) && isfinite(m->G * hev__fwd_wheel_omega(f, f->y)) && m->vplan_V > 0
               ? hev_pmsm_operate_env(&m->p, t_ref, pmsm_env(f, t_ref < 0 ? -1 : 1), &op, NULL)
               : hev_pmsm_operate(&m->p, t_ref, m->G * hev__fwd_wheel_omega(f, f->y),
                                  m->vplan_V, &op, NULL);
  m->idr_A = rc == HEV_EINFEASIBLE ? 0.0 : op.id_A;
  m->iqr_A = rc == HEV_EINFEASIBLE ? 0.0 : op.iq_A;
}

/* The pedal's force as the machine's current references. */
void hev__fwd_pmsm_apply(hev_forward *f, double u, double t_env_neg, double v0) {
  pmsm_drive *m = &f->pm;
  double t_ref = f->f_cmd_N * f->r_m / m->kpos;
  if (u < 0) { /* the machine takes its regen share, the friction brakes the rest */
    if (isnan(t_env_neg)) t_env_neg = pmsm_env_neg(f);
    double f_regen = -t_env_neg * m->kneg / f->r_m * hev__regen_share(&f->v.control, v0);
    double fm = f->f_fric_N > f_regen ? f->f_fric_N : f_regen;
    t_ref = fm * f->r_m / m->kneg;
    f->f_fric_N -= fm;
  }
  f->f_cmd_N = 0.0;
  pmsm_reference(f, t_ref);
}

/* The averaged loop's currents at the step's end speed (output only). */
void hev__fwd_pmsm_end_currents(hev_forward *f) {
  hev_pmsm_current_ss(&f->pm.p, f->pm.idr_A, f->pm.iqr_A, f->pm.G * hev__fwd_wheel_omega(f, f->y),
                      f->pm.vmax_V, &f->y[Y_ID], &f->y[Y_IQ]);
}

/* T_e and the electric power at the state now, for the outputs. */
double hev__fwd_pmsm_torque(const hev_forward *f, double *p_W) {
  const pmsm_drive *m = &f->pm;
  if (!f->use_pmsm) return *p_W = 0.0, 0.0;
  double dy[Y_N], wm = m->G * hev__fwd_wheel_omega(f, f->y), vd, vq;
  if (m->averaged) { /* steady state: the voltages of di/dt = 0 */
    hev_pmsm_voltage_ss(&m->p, f->y[Y_ID], f->y[Y_IQ], wm, &vd, &vq);
    *p_W = 1.5 * (vd * f->y[Y_ID] + vq * f->y[Y_IQ]);
    return hev_pmsm_torque_Nm(&m->p, f->y[Y_ID], f->y[Y_IQ]);
  }
  hev_pmsm_pi pi = m->pi;
  pi.xd_V = f->y[Y_XD];
  pi.xq_V = f->y[Y_XQ];
  hev_pmsm_pi_output(&pi, &m->p, m->idr_A, m->iqr_A, f->y[Y_ID], f->y[Y_IQ], wm, m->vmax_V, &vd,
                     &vq, &dy[Y_XD], &dy[Y_XQ]);
  *p_W = 1.5 * (vd * f->y[Y_ID] + vq * f->y[Y_IQ]);
  return hev_pmsm_torque_Nm(&m->p, f->y[Y_ID], f->y[Y_IQ]);
}
