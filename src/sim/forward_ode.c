/* The forward engine's motion within an output step: the ODE's right-hand
 * side, GSL's steppers (rkf45; msbdf with slip, rkf45 where it stalls), the
 * plain vehicle's closed form (motion.h) and the stop located inside a step. */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <string.h>

#include "hevsim/motion.h"
#include "sim/forward_internal.h"
#include "sim/forward_ode.h"

/* The analytic loop's first ODE step in an output step (s): the new
   references' transient starts there (the fast pole, 1/w_c = 0.5 ms). */
#define CF_H0_S 1e-4

/* Road loads at v with the grade of the step (same formulas as road.c's
 * hev_road_load_N for v > 0, extended smoothly to v < 0 so the stop can be
 * located; duplicated here so the rolling sign does not flip at v = 0). */
void hev__fwd_road_forces(const hev_forward *f, double v, double *aero, double *roll,
                          double *grade) {
  const hev_road *r = &f->road;
  double va = v + r->wind_mps;
  *aero = r->aero1_Nspm * v + r->aero2_Ns2pm2 * va * fabs(va);
  *roll = f->cos_g * (r->roll0_N + r->roll2_Ns2pm2 * v * v);
  *grade = r->mg_N * f->sin_g;
}

/* m dv/dt = F_trac + F_fric - F_road(v), the road-load energies and the
 * traction work; the PMSM's states with its dynamics, slip's with slip. */
int hev__fwd_rhs(double t, const double y[], double dy[], void *par) {
  const hev_forward *f = par;
  if (f->opt.slip) return hev__fwd_rhs_slip(f, y, dy);
  double fp = f->f_cmd_N;
  if (f->pm.cf_on) fp = hev__fwd_pmsm_cf_force(par, t, y);
  else if (f->use_pmsm) fp = hev__fwd_pmsm_rhs(f, y, dy);
  double ft = f->f_fric_N + fp;
  double v = y[Y_V], fa, fr, fg;
  hev__fwd_road_forces(f, v, &fa, &fr, &fg);
  double net = ft - fa - fg, acc = (net - fr) / f->m_ode_kg;
  if (!f->moving && v <= 0) { /* at rest: static rolling, never backwards */
    double band = f->cos_g * f->road.roll0_N;
    acc = net > band ? (net - band) / f->m_ode_kg : 0.0;
    v = 0.0;
  }
  dy[Y_V] = acc;
  dy[Y_X] = v;
  dy[Y_AERO] = fa * v;
  dy[Y_ROLL] = fr * v;
  dy[Y_GRADE] = fg * v;
  dy[Y_WORK] = ft * v;
  return GSL_SUCCESS;
}

/* Slip: the tyre makes the wheel speeds stiff (eigenvalue ~ r^2 N mu'(s) /
 * (J max(v, v_eps)), 1e3-1e5 1/s), so GSL's BDF stepper with the Jacobian. */
static int solver_setup_slip(hev_forward *f, hev_err *e) {
  f->sys = (gsl_odeiv2_system){hev__fwd_rhs, hev__fwd_jac_slip, (size_t)(f->ys + S_N), f};
  f->ode = gsl_odeiv2_driver_alloc_y_new(&f->sys, gsl_odeiv2_step_msbdf, 1e-3, f->opt.atol_mps,
                                         f->opt.rtol);
  if (!f->ode) return hev_error_set(e, HEV_ENOMEM, "out of memory");
  f->stp = f->ode->s;
  f->ctl = f->ode->c;
  f->evo = f->ode->e;
  size_t n = f->sys.dimension;
  f->stp_rk = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rkf45, n);
  f->ctl_rk = gsl_odeiv2_control_standard_new(f->opt.atol_mps, f->opt.rtol, 1.0, 0.0);
  f->evo_rk = gsl_odeiv2_evolve_alloc(n);
  if (!f->stp_rk || !f->ctl_rk || !f->evo_rk) return hev_error_set(e, HEV_ENOMEM, "out of memory");
  return HEV_OK;
}

/* An explicit Runge-Kutta stepper T for n states. */
static int rk_alloc(hev_forward *f, const gsl_odeiv2_step_type *T, size_t n,
                    gsl_odeiv2_system *sys, gsl_odeiv2_step **stp, gsl_odeiv2_control **ctl,
                    gsl_odeiv2_evolve **evo, hev_err *e) {
  *sys = (gsl_odeiv2_system){hev__fwd_rhs, NULL, n, f};
  *stp = gsl_odeiv2_step_alloc(T, n);
  /* Tolerance on the speed; the other states get the same relative one. */
  *ctl = gsl_odeiv2_control_standard_new(f->opt.atol_mps, f->opt.rtol, 1.0, 0.0);
  *evo = gsl_odeiv2_evolve_alloc(n);
  if (!*stp || !*ctl || !*evo) return hev_error_set(e, HEV_ENOMEM, "out of memory");
  return HEV_OK;
}

int hev__fwd_solver_setup(hev_forward *f, hev_err *e) {
  if (f->opt.slip) return solver_setup_slip(f, e);
  int dyn = f->use_pmsm && !f->pm.averaged && !f->pm.analytic;
  int rc = rk_alloc(f, gsl_odeiv2_step_rkf45, dyn ? Y_NPM : NY_PLAIN, &f->sys, &f->stp, &f->ctl,
                    &f->evo, e);
  /* The analytic loop's saturated stretches: Cash-Karp at the same
     tolerances (its steps there are mostly at the explicit stability limit:
     13 % fewer than rkf45's on IM240, the same 6 evaluations a step). */
  if (!rc && f->use_pmsm && f->pm.analytic)
    rc = rk_alloc(f, gsl_odeiv2_step_rkck, Y_NPM, &f->sys_dyn, &f->stp_dyn, &f->ctl_dyn,
                  &f->evo_dyn, e);
  return rc;
}

void hev__fwd_solver_free(hev_forward *f) {
  if (f->ode) { /* with its step, control, evolve */
    gsl_odeiv2_driver_free(f->ode);
    if (f->evo_rk) gsl_odeiv2_evolve_free(f->evo_rk);
    if (f->ctl_rk) gsl_odeiv2_control_free(f->ctl_rk);
    if (f->stp_rk) gsl_odeiv2_step_free(f->stp_rk);
  } else {
    if (f->evo) gsl_odeiv2_evolve_free(f->evo);
    if (f->ctl) gsl_odeiv2_control_free(f->ctl);
    if (f->stp) gsl_odeiv2_step_free(f->stp);
  }
  if (f->evo_dyn) gsl_odeiv2_evolve_free(f->evo_dyn);
  if (f->ctl_dyn) gsl_odeiv2_control_free(f->ctl_dyn);
  if (f->stp_dyn) gsl_odeiv2_step_free(f->stp_dyn);
}

/* locate_stop's function: the speed after one fixed step of h from (t0,
 * y0) with the moving law, the state in c->yt; at the whole step h_end the
 * evolve's own end speed (v < 0: the bracket). NAN (the status in c->st)
 * when the step fails. */
typedef struct stop_ctx {
  hev_forward *f;
  double t0, h_end, v_end;
  const double *y0;
  double *yt;
  int st;
} stop_ctx;

static double v_after(double h, void *u) {
  stop_ctx *c = u;
  double err[Y_N];
  if (h == c->h_end) return c->v_end;
  memcpy(c->yt, c->y0, Y_N * sizeof *c->yt);
  if (h == 0.0) return c->y0[Y_V];
  gsl_odeiv2_step_reset(c->f->stp);
  int st = gsl_odeiv2_step_apply(c->f->stp, c->t0, h, c->yt, err, NULL, NULL, &c->f->sys);
  if (st != GSL_SUCCESS) return c->st = st, (double)NAN;
  return c->yt[Y_V];
}

/* The stop inside an ODE step: from (t0, y0) with v > 0 to a step that ended
 * with v < 0 (in y), find h with v(t0 + h) = 0 by GSL's Brent
 * (hev_root_brent_ws_tol, to 1e-15 s) on single fixed steps with the moving
 * law, bracketed by the evolve's end speed (a fixed-step replay of the whole
 * step need not cross: the slip model's BDF stepper restarts at order 1 from
 * y0; then the stop comes out at the step's end): the end of its last
 * bracket where v <= 0; y gets the state there with v = 0. GSL_SUCCESS and
 * *h_out, or the GSL status of a step that failed (GSL_FAILURE: Brent
 * refused). (Regula falsi, Illinois, on the same bracket, to |v| < 1e-13 m/s
 * before.) */
static int locate_stop(hev_forward *f, double t0, const double *y0, double h_neg, double *y,
                       double *h_out) {
  double yt[Y_N], r, lo, hi;
  stop_ctx c = {f, t0, h_neg, y[Y_V], y0, yt, GSL_SUCCESS};
  int rc = hev_root_brent_ws_tol(f->root, v_after, &c, 0.0, h_neg, 1e-15, 1e-15, &r, &lo, &hi);
  if (c.st != GSL_SUCCESS) return c.st;
  if (rc) return GSL_FAILURE;
  if (hi < h_neg) { /* else y is the evolve's end state */
    v_after(hi, &c); /* the state at hi (the last evaluation may be another point) */
    if (c.st != GSL_SUCCESS) return c.st;
    memcpy(y, yt, f->sys.dimension * sizeof *y);
  }
  y[Y_V] = 0.0;
  *h_out = hi;
  return GSL_SUCCESS;
}

/* The plain vehicle (no PMSM, no slip, still air or a head wind) under the
 * held force in closed form (motion.h): the moving law of the right-hand
 * side is m v' = A - B v - C v^2 for v + w >= 0, and from rest the static law hands over to
 * it when the net force beats the static rolling band (rhs: acc = (net -
 * band) / m, the moving law's value at v = 0), else the car stays. A stop
 * ends the motion (slowing down through 0, the moving law's A < 0 is the
 * static law's net < band: it stays). The energies from the integrals of v,
 * v^2, v^3. 0 when done, -1 when the law is not one of these (the ODE). */
static int integrate_closed(hev_forward *f, double t0, double t1) {
  const hev_road *r = &f->road;
  double w = r->wind_mps, v0 = f->y[Y_V], ft = f->f_fric_N + f->f_cmd_N;
  if (!f->opt.closed_form || f->opt.slip || f->use_pmsm || !(w >= 0) || !(v0 >= 0)) return -1;
  double fg = r->mg_N * f->sin_g, band = f->cos_g * r->roll0_N;
  hev_motion_law law = {f->m_ode_kg, ft - fg - band - r->aero2_Ns2pm2 * w * w,
                        r->aero1_Nspm + 2 * r->aero2_Ns2pm2 * w,
                        r->aero2_Ns2pm2 + f->cos_g * r->roll2_Ns2pm2};
  hev_motion_end e;
  if (hev_motion_solve(&law, v0, t1 - t0, &e)) return -1;
  double *y = f->y, x = e.x_m, i2 = e.v2_m2ps, i3 = e.v3_m3ps2;
  y[Y_V] = e.v_mps;
  y[Y_X] += x;
  y[Y_AERO] += r->aero1_Nspm * i2 + r->aero2_Ns2pm2 * (i3 + 2 * w * i2 + w * w * x);
  y[Y_ROLL] += f->cos_g * (r->roll0_N * x + r->roll2_Ns2pm2 * i3);
  y[Y_GRADE] += fg * x;
  y[Y_WORK] += ft * x;
  f->moving = y[Y_V] > 0;
  f->ode_steps++;
  return 0;
}

/* Slip: BDF (msbdf) stalls where the PMSM's PI current loop slides along
 * its voltage limit (the clamp's anti-windup switches the integrator on and
 * off with the state: a discontinuous right-hand side, typically while the
 * car starts to move at full pedal; the step size fell below 1e-13 s and the
 * run failed). Such an output step is integrated again from its last good
 * state with the explicit rkf45 at the same tolerances (slower on the stiff
 * tyre, but it steps through the switching); 1 = switched now. */
static int rk_fallback(hev_forward *f, int on) {
  if (!f->stp_rk) return 0;
  if (on && f->stp != f->stp_rk) {
    f->stp = f->stp_rk, f->ctl = f->ctl_rk, f->evo = f->evo_rk;
    gsl_odeiv2_evolve_reset(f->evo);
    f->rk_steps++;
    return 1;
  }
  if (!on && f->stp == f->stp_rk) { /* back to BDF for the next output step */
    f->stp = f->ode->s, f->ctl = f->ode->c, f->evo = f->ode->e;
    gsl_odeiv2_step_reset(f->stp);
    gsl_odeiv2_evolve_reset(f->evo);
  }
  return 0;
}

/* The analytic loop's vehicle-only solver and the dynamic loop's swapped
 * (their last step sizes with them). */
static void swap_dynamic(hev_forward *f) {
  gsl_odeiv2_system sys = f->sys;
  gsl_odeiv2_step *stp = f->stp;
  gsl_odeiv2_control *ctl = f->ctl;
  gsl_odeiv2_evolve *evo = f->evo;
  double h = f->h_s;
  f->sys = f->sys_dyn, f->stp = f->stp_dyn, f->ctl = f->ctl_dyn, f->evo = f->evo_dyn;
  f->h_s = f->h_dyn_s;
  f->sys_dyn = sys, f->stp_dyn = stp, f->ctl_dyn = ctl, f->evo_dyn = evo;
  f->h_dyn_s = h;
}

static int integrate_ode(hev_forward *f, double t0, double t1);

/* At most this many switches to the dynamic loop in one output step; then it
   stays (a PI sliding on and off its voltage limit). */
#define CF_SWITCHES 8

/* The analytic loop's ODE step from (tp, y0) saw the PI saturated: back to
 * tp, the closed form's currents there, on with the dynamic loop's ODE. */
static void to_dynamic(hev_forward *f, double tp, const double *y0) {
  memcpy(f->y, y0, Y_N * sizeof *y0);
  hev__fwd_pmsm_cf_end(f, tp);
  swap_dynamic(f);
  gsl_odeiv2_evolve_reset(f->evo);
  f->h_s = CF_H0_S;
  f->pm.cf_switches++;
  f->pm.cf_fallback_segments++;
}

/* The dynamic loop's step ended with the PI within its limit: the closed
 * form again from the state at t. */
static void to_closed(hev_forward *f, double t) {
  swap_dynamic(f);
  hev__fwd_pmsm_cf_start(f, t);
  gsl_odeiv2_evolve_reset(f->evo);
  f->h_s = CF_H0_S;
}

/* pmsm.current_loop analytic, after an ODE step from (tp, y0) to *t: 1 when
 * it was undone (the closed form saturated within it); else to the closed
 * form again when the dynamic loop's PI is back within its limit. */
static int cf_switch(hev_forward *f, double *t, double tp, const double *y0, int undo) {
  pmsm_drive *m = &f->pm;
  if (undo) {
    if (!m->cf_on || !m->cf_sat) return 0;
    double h = *t - tp;
    *t = tp;
    if (h > CF_H0_S) { /* again from tp with half the step: closer to where it saturates */
      memcpy(f->y, y0, Y_N * sizeof *y0);
      gsl_odeiv2_evolve_reset(f->evo);
      f->h_s = 0.5 * h;
      return 1;
    }
    to_dynamic(f, tp, y0);
    return 1;
  }
  if (!m->cf_on && m->cf_switches <= CF_SWITCHES && !hev__fwd_pmsm_saturated(f))
    to_closed(f, *t);
  return 0;
}

/* pmsm.current_loop analytic: the vehicle under the closed form's currents
 * (forward_pmsm.h, pmsm_loop.h) while the PI stays within its voltage
 * limit; an ODE step in which an evaluation finds it saturated is undone
 * and the dynamic loop's ODE goes on from its start until a step ends
 * within the limit. */
static int integrate_analytic(hev_forward *f, double t0, double t1) {
  hev__fwd_pmsm_cf_start(f, t0);
  f->pm.cf_switches = 0;
  f->h_s = CF_H0_S;
  int rc = integrate_ode(f, t0, t1);
  if (f->pm.cf_on) hev__fwd_pmsm_cf_end(f, t1);
  else swap_dynamic(f); /* the currents are the ODE's */
  return rc;
}

/* Integrate the held inputs from t0 to t1 (state in f->y). */
int hev__fwd_integrate(hev_forward *f, double t0, double t1) {
  if (!integrate_closed(f, t0, t1)) return HEV_OK;
  if (f->use_pmsm && f->pm.analytic) return integrate_analytic(f, t0, t1);
  return integrate_ode(f, t0, t1);
}

/* The held inputs from t0 to t1 by the ODE solver. */
static int integrate_ode(hev_forward *f, double t0, double t1) {
  double t = t0, y0[Y_N];
  rk_fallback(f, 0);
  gsl_odeiv2_evolve_reset(f->evo);
  if (f->opt.slip) gsl_odeiv2_step_reset(f->stp); /* BDF history: inputs changed */
  f->moving = f->y[Y_V] > 0;
  if (f->h_s > t1 - t0) f->h_s = t1 - t0;
  while (t < t1) {
    double tp = t;
    memcpy(y0, f->y, sizeof y0);
    f->pm.cf_sat = 0; /* analytic: this step's evaluations say */
    int st = gsl_odeiv2_evolve_apply(f->evo, f->ctl, f->stp, &f->sys, &t, t1, &f->h_s, f->y);
    f->ode_steps++;
    if (st != GSL_SUCCESS && rk_fallback(f, 1)) { /* again from the last good state */
      memcpy(f->y, y0, sizeof y0);
      t = tp;
      f->h_s = 1e-6;
      continue;
    }
    if (st != GSL_SUCCESS)
      return hev_error_set(&f->err, HEV_ENOCONV, "%s at t=%.3f s: ODE solver failed (%s)",
                           f->v.info.name, tp, gsl_strerror(st));
    if (f->pm.analytic && cf_switch(f, &t, tp, y0, 1)) continue;
    if (f->moving && f->y[Y_V] < 0) {
      double h_stop;
      if ((st = locate_stop(f, tp, y0, t - tp, f->y, &h_stop)) != GSL_SUCCESS)
        return hev_error_set(&f->err, HEV_ENOCONV, "%s at t=%.3f s: locating the stop failed (%s)",
                             f->v.info.name, tp, gsl_strerror(st));
      t = tp + h_stop;
      f->moving = 0;
      gsl_odeiv2_evolve_reset(f->evo);
      if (f->opt.slip) gsl_odeiv2_step_reset(f->stp);
    } else if (f->y[Y_V] > 0) {
      f->moving = 1;
    } else if (f->y[Y_V] < 0) {
      f->y[Y_V] = 0.0; /* at rest: the static law keeps v at 0 */
      if (f->opt.slip) gsl_odeiv2_step_reset(f->stp);
    }
    if (f->h_s < 1e-12) f->h_s = 1e-12;
    if (f->pm.analytic && t < t1) cf_switch(f, &t, tp, y0, 0);
  }
  return HEV_OK;
}
