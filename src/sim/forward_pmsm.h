/* Inside the forward engine: the PMSM drive (pmsm.h) between the driver's
 * pedal and the wheels: its references, envelopes, current-loop right-hand
 * side and outputs (forward_pmsm.c). */
#ifndef HEVSIM_FORWARD_PMSM_H
#define HEVSIM_FORWARD_PMSM_H

#include "hevsim/forward.h"
#include "hevsim/gearbox.h"
#include "hevsim/pmsm.h"
#include "hevsim/pmsm_loop.h"

typedef struct pmsm_drive {
  hev_pmsm_params p;
  hev_pmsm_pi pi;
  hev_gearbox *gb;
  double G;            /* motor speed / wheel speed */
  double kpos, kneg;   /* wheel torque per motor torque, motoring / generating */
  double vdc_V, vmax_V;
  double vplan_V;      /* bus voltage the references are planned for */
  double idr_A, iqr_A; /* current references, held over a step */
  int averaged;        /* pmsm.current_loop averaged: currents = hev_pmsm_current_ss */
  int analytic;        /* pmsm.current_loop analytic: the closed form between saturations */
  int cf_on;           /* this output step runs the closed form (from cf_t0_s) */
  int cf_sat;          /* an evaluation of it found the PI saturated */
  double cf_t0_s;
  hev_pmsm_loop cf;    /* the step's closed form */
  int cf_switches;     /* this output step's switches to the dynamic loop */
  int cf_fallback_segments; /* the run's stretches integrated as dynamic */
  hev_pmsm_env env[2]; /* envelopes of the step's start [0] motoring, [1] braking */
} pmsm_drive;

/* The machine's parameters, PI gains, gearbox and rotor inertia (added to
 * f->m_ode_kg). HEV_OK or the parameter check's / gearbox's code. */
int hev__fwd_pmsm_setup(hev_forward *f, hev_err *e);
/* Wheel torque of T_e at the currents of y (N m, through the gearbox). */
double hev__fwd_pmsm_wheel_torque_Nm(const hev_forward *f, const double y[]);
/* Wheel force (N) at state y; the currents' and integrators' rates into dy
 * (dynamic loop; the averaged loop has no current states). */
double hev__fwd_pmsm_rhs(const hev_forward *f, const double y[], double dy[]);
/* Gearbox factors, voltage limit and (env != 0) the motoring envelope at
 * the step's start; returns its torque (N m at the motor; 0 without env);
 * *t_env_neg = NAN. */
double hev__fwd_pmsm_prepare(hev_forward *f, int env, double *t_env_neg);
/* The pedal's wheel force (f->f_cmd_N, or braking f->f_fric_N) as the
 * machine's current references: braking takes its regen share of the friction
 * force (t_env_neg: the braking envelope, NAN: searched now). f->f_cmd_N = 0. */
void hev__fwd_pmsm_apply(hev_forward *f, double u, double t_env_neg, double v0);
/* Analytic loop: the closed form of the PI loop from the state f->y at t0_s
 * for the held references (cf_on = 1, cf_sat = 0). */
void hev__fwd_pmsm_cf_start(hev_forward *f, double t0_s);
/* Analytic loop: the wheel force (N) at time t_s and vehicle state y with
 * the closed form's currents; cf_sat = 1 where the PI's output saturates. */
double hev__fwd_pmsm_cf_force(hev_forward *f, double t_s, const double y[]);
/* The PI's output saturated at the state f->y (dynamic loop's states). */
int hev__fwd_pmsm_saturated(const hev_forward *f);
/* Analytic loop: the currents and integrators at t_s into f->y (cf_on = 0). */
void hev__fwd_pmsm_cf_end(hev_forward *f, double t_s);
/* Averaged loop: the currents at the step's end into f->y, for the output. */
void hev__fwd_pmsm_end_currents(hev_forward *f);
/* T_e (N m) at the end of the step and its electric power 1.5 (v_d i_d +
 * v_q i_q) in *p_W; 0 and 0 without the PMSM. */
double hev__fwd_pmsm_torque(const hev_forward *f, double *p_W);

#endif
