/* Design points of one battery-electric vehicle in lanes (batch_bev.h).
 * Each lane takes bev.c's step and sim.c's accounting for a battery on the
 * motor's terminals (a constant rint cell, battery.c's simple path), a
 * gearbox of constant efficiency in gear 1 and a grid-loss motor, with the
 * same IEEE operations in the same order as motor.c (hev_motor_eval),
 * gearbox.c (input/output torque), battery.c (limits, step_power, advance)
 * driveline.c (regeneration) and road.c (road load); -std=c11 keeps
 * contraction off, and sqrt and division round the same in lanes as in
 * scalars, so a lane gets its scalar run's numbers. Every branch of those functions is a select here;
 * the branches the scalar step would leave the trace or iterate on (the
 * powertrain short of the demand, the charge limit on regeneration, an
 * empty pack's drag, adhesion) mark the lane for hev_sim_run instead. */
#include "sim/batch_bev.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "component/component_views.h"
#include "hevsim/battery.h"
#include "hevsim/cycle.h"
#include "hevsim/gearbox.h"
#include "hevsim/motor.h"

#define NL HEV_BBEV_LANES
#define VL 4             /* doubles per vector (AVX2: 256 bits) */
#define NG (NL / VL)     /* vectors of lanes */
#define INLINE static inline __attribute__((always_inline))
/* Every function taking or giving a vector is inlined into the two
 * steppers below: no call crosses the ABI the warning is about. */
#pragma GCC diagnostic ignored "-Wpsabi"

/* GCC vector extensions: arithmetic and comparisons element by element
 * (lowered to SSE2 pairs in the portable build, one AVX2 instruction in
 * the AVX2 one); a comparison gives a mask of all ones or 0 per element. */
typedef double vd __attribute__((vector_size(32)));
typedef long vl __attribute__((vector_size(32)));
typedef int vi __attribute__((vector_size(16)));
#define SEL(m, a, b) ((vd)(((vl)(a) & (m)) | ((vl)(b) & ~(m))))
#define AT(x, l) ((x)[(l) / VL][(l) % VL]) /* lane l of the vectors x */

struct hev__bbev {
  const hev_vehicle_params *v;
  hev_motor *mot;
  hev_battery *batt;
  hev__motor_view m;
  hev__battery_view bt;
  double ratio, eta, spin_Nm, spin_k; /* gearbox, gear 1 (bev.c never shifts) */
  double regen_f, regen_v_min, r_m;
  int avx2; /* the AVX2 lanes (the processor has them and not set portable) */
  struct lanes *s; /* the lanes' state (aligned, owned) */
  const hev_cycle *dist_c; /* the last cycle run and its distance (summaries) */
  double dist_m;
};

/* The lanes' state and run sums: lane l is element l % VL of vector l / VL. */
typedef struct lanes {
  vd soc[NG], q[NG], aux[NG], fail[NG]; /* q: the cell's capacity, A s */
  vd F[NG], f_in[NG], f_roll[NG], f_aero[NG], f_gr[NG]; /* this step's demand */
  vd adh[NG]; /* this step's |F| at or above 0.2 mu m g: adhesion to be tested */
  /* the lanes' roads (hev_road): m_eff, rolling, aero, wind, m g, 0.2 mu m g */
  vd m_eff[NG], roll0[NG], roll2[NG], aero1[NG], aero2[NG], wind[NG], mg[NG], adh_min[NG];
  vd aero[NG], roll[NG], grade[NG], kin[NG], trac[NG], brk[NG], regen[NG], batt[NG];
  vd l_brk[NG], l_gb[NG], l_mot[NG], l_inv[NG], l_aux[NG], l_bat[NG];
  vd dist[NG], dur[NG], clips[NG], smin[NG], smax[NG];
  vd mt[4][NG], me[NG], dm1[NG], dm0[NG]; /* modes stop, electric, regen, brake */
} lanes;

/* One step's inputs shared by every lane (the cycle's): sim.c's demand
 * (mean speed, acceleration, grade's cos and sin as road.c's grade_trig),
 * and whether the car moves (else no road load: hev_demand_set). */
typedef struct step_in {
  double dt, vm, w_out, a, cos_g, sin_g;
  int moving;
} step_in;

/* ---- the components, as their modules compute them ---- */

INLINE vd vabs(vd x) { return (vd)((vl)x & 0x7fffffffffffffffL); } /* fabs: the sign bit off */

INLINE vd vsqrt(vd x) { /* correctly rounded, as sqrt */
  vd r;
  for (int e = 0; e < VL; e++) r[e] = sqrt(x[e]);
  return r;
}

/* minpos(a, b) = a < b ? a : b, and the like */
INLINE vd vmin(vd a, vd b) { return SEL(a < b, a, b); }

/* motor.c envelope: constant torque then constant power */
INLINE vd envelope(double t_pk, double p_pk, vd aw) {
  return SEL(aw * t_pk > p_pk, p_pk / aw, (vd){0} + t_pk);
}

/* motor.c grid_loss's speed half for w >= 0, the same in every lane (one
 * wheel speed per step): the row and its fraction. */
typedef struct grid_row {
  const double *row; /* loss_W + i nt */
  double fx;
} grid_row;

INLINE grid_row grid_row_of(const hev__motor_view *m, double w) {
  double wc = w < m->w_max ? w : m->w_max; /* fmin: a NaN takes the bound */
  double fi = wc * m->inv_dw;
  int i = (int)fi;
  if (i > m->nw - 2) i = m->nw - 2;
  return (grid_row){m->loss_W + i * m->nt, fi - i};
}

/* motor.c grid_loss: the torque half in lanes on row gr */
INLINE vd grid_loss(const hev__motor_view *m, grid_row gr, vd t) {
  vd tc = SEL(t > -m->t_grid, t, (vd){0} - m->t_grid);
  tc = SEL(tc < m->t_grid, tc, (vd){0} + m->t_grid);
  vd fj = (tc + m->t_grid) * m->inv_dt;
  vi j = __builtin_convertvector(fj, vi), cj = j > m->nt - 2; /* a mask */
  j = (j & ~cj) | (((vi){0} + (m->nt - 2)) & cj);
  vd fx = (vd){0} + gr.fx, fy = fj - __builtin_convertvector(j, vd);
  vd z0, z1, z2, z3;
  for (int e = 0; e < VL; e++) {
    const double *z = gr.row + j[e];
    z0[e] = z[0], z1[e] = z[1], z2[e] = z[m->nt], z3[e] = z[m->nt + 1];
  }
  vd a = z0 + fy * (z1 - z0);
  vd b = z2 + fy * (z3 - z2);
  return a + fx * (b - a);
}

/* motor.c inverter_loss_W */
INLINE vd inverter_loss(const hev__motor_view *m, vd w, vd t, vd pm) {
  vd f = SEL(pm >= 0, (vd){0} + m->inv_mot_f, (vd){0} + m->inv_gen_f);
  if (m->inv_w_base > 0) { /* the same for every lane */
    vd aw = vabs(w);
    return f * vabs(t) * SEL(aw > m->inv_w_base, aw, (vd){0} + m->inv_w_base);
  }
  return f * vabs(pm);
}

/* gearbox.c drag_at_ratio_Nm without a pump (not a CVT) */
INLINE vd drag(const hev__bbev *b, vd torque_Nm, double w_out) {
  if (w_out == 0.0) return (vd){0};
  double t = (0.0 + b->spin_Nm) + b->spin_k * fabs(w_out * b->ratio);
  return SEL(torque_Nm == 0.0, (vd){0}, (vd){0} + (w_out > 0 ? t : -t));
}

/* gearbox.c geared_torque_Nm of a constant efficiency */
INLINE vd geared(const hev__bbev *b, vd t_out, double w_out) {
  vd p_out = t_out * w_out;
  vl forward = (p_out > 0) | ((p_out == 0) & (t_out > 0));
  return SEL(forward, t_out / (b->ratio * b->eta), t_out * b->eta / b->ratio);
}

/* hev_gearbox_input_torque_Nm, its loss in *loss_W */
INLINE vd gear_in(const hev__bbev *b, vd t_out, double w_out, vd *loss_W) {
  vd t_in = geared(b, t_out, w_out);
  t_in += drag(b, t_out, w_out);
  *loss_W = t_in * (w_out * b->ratio) - t_out * w_out;
  return t_in;
}

/* hev_gearbox_output_torque_Nm */
INLINE vd gear_out(const hev__bbev *b, vd t_in, double w_out) {
  vd tp = drag(b, t_in, w_out), t = t_in - tp;
  vd guess = t * b->ratio, tg = SEL(guess != 0.0, tp, (vd){0});
  vd tin = (geared(b, guess, w_out) + tg) - tg;
  vd out = SEL(tin != 0.0, guess * t / tin, (vd){0});
  return SEL((t_in == 0.0) | (t == 0.0), (vd){0}, out);
}

/* ---- the lanes' step ---- */

/* The battery's current bounds (battery.c i_bound, simple) and the limits
 * they give (hev_battery_max_discharge_W / _max_charge_W). */
INLINE void batt_bounds(const hev__battery_view *bt, vd soc, vd q_As, double dt, vd *ld,
                        vd *lc, vd *pdis, vd *pchg) {
  vd qd = (soc - bt->soc_min) * q_As, qc = (bt->soc_max - soc) * q_As, z = {0};
  vd d = vmin((vd){0} + bt->ilim_dis_A, SEL(qd <= 0, z, qd / dt));
  vd c = vmin((vd){0} + bt->ilim_chg_A, SEL(qc > 0, qc / (bt->coulombic_eff * dt), z));
  *ld = SEL(d > 0, d, z), *lc = SEL(c > 0, c, z);
  double E = bt->e_V, R = bt->r_ohm;
  vd pd = bt->ncell * ((E - R * *ld) * *ld), pc = -bt->ncell * ((E - R * -*lc) * -*lc);
  *pdis = SEL(pd > 0, pd, z), *pchg = SEL(pc > 0, pc, z);
}

/* hev_battery_step_power and advance (power_root for E > 0): *soc moves;
 * the step's chemical energy, loss and terminal power out; the mask of
 * the clipped lanes returned. */
INLINE vl batt_step(const hev__battery_view *bt, vd *soc, vd q_As, vd p, double dt, vd ld,
                    vd lc, vd *chem_J, vd *loss_J, vd *power_W) {
  double E = bt->e_V, R = bt->r_ohm, eta = bt->coulombic_eff;
  vd z = {0}, dir = SEL(p >= 0, z + 1.0, z - 1.0), lim = SEL(p >= 0, ld, lc);
  vd pc = p / bt->ncell, pmax = vabs((E - R * (dir * lim)) * (dir * lim));
  vl clipped = vabs(pc) > pmax * (1 + 1e-12) + 1e-6;
  vd d = E * E - 4 * R * pc, root = 2 * pc / (E + vsqrt(SEL(d > 0, d, z)));
  vd i = SEL(clipped, dir * lim, root);
  i = SEL(vabs(i) > lim, dir * lim, i);
  vd v_mean = E - R * i;
  vd chem = E * i * dt * SEL(i < 0, z + eta, z + 1.0);
  vd heat = R * i * i * dt + SEL(i < 0, E * (1 - eta) * (-i) * dt, z);
  vd dq = SEL(i >= 0, i * dt * 1.0, eta * i * dt);
  vd s = *soc - dq / q_As;
  *soc = SEL(s < 0, z, SEL(s > 1, z + 1.0, s));
  *chem_J = bt->ncell * chem - bt->ncell * 0.0; /* chem_J - cap_dJ */
  *loss_J = bt->ncell * heat;
  *power_W = bt->ncell * v_mean * i;
  return clipped;
}

/* The motor's point at (w >= 0, t) as hev_motor_eval: *loss, *inv, the
 * electric power returned, the clipped lanes' mask in *clipped. */
INLINE vd motor_at(const hev__motor_view *m, vd w, grid_row gr, vd t, vd tmax, vd tmin, vd *loss,
                   vd *inv, vl *clipped) {
  *clipped = (vabs(w) > m->w_lim) | (t > tmax) | (t < tmin);
  t = SEL(t > tmax, tmax, SEL(t < tmin, tmin, t));
  vd l = grid_loss(m, gr, t), mech = t * w, pm = t * w + l;
  *loss = l, *inv = inverter_loss(m, w, t, pm);
  return mech + l + *inv;
}

INLINE int any(vl m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }

/* The motor torque bev_step takes (propulsion, regeneration within the
 * generating envelope, zero), the gearbox's output torque and loss;
 * *t_p and *t_r for the caller's tests. A side no lane of the group takes
 * (propelling or braking: the lanes share the cycle, so mostly all or
 * none) is not computed: its select would not pick it (zeros instead). */
INLINE vd lane_torque(const hev__bbev *b, vd F, double vm, double w_out, vd tmin, vd *t_p,
                      vd *t_r, vd *t_out, vd *gl) {
  vd tw = F * b->r_m, glp = {0}, glr = {0}, x, z = {0}, trf = z, to_r = z;
  vl prop = F > 0.0, brake = F < 0.0;
  *t_p = z, *t_r = z;
  if (any(prop)) *t_p = gear_in(b, tw, w_out, &glp);
  if (any(brake)) {
    double share = b->regen_f;
    if (vm < b->regen_v_min) share *= vm / b->regen_v_min; /* driveline.c hev__regen_share */
    vd tr = gear_in(b, tw * share, w_out, &x);
    *t_r = SEL(tr < tmin, tmin, tr);
    trf = SEL(*t_r > 0.0, z, *t_r);
    to_r = gear_out(b, trf, w_out);
    gear_in(b, to_r, w_out, &glr);
  }
  *t_out = SEL(prop, tw, SEL(brake, to_r, z));
  *gl = SEL(prop, glp, SEL(brake, glr, z));
  return SEL(prop, *t_p, SEL(brake, trf, z));
}

/* Which lanes the scalar step would take elsewhere: propulsion beyond the
 * motor or the pack (a trace miss), regeneration at the charge limit, an
 * empty pack's drag. */
INLINE vl leaves(vd F, vd t_p, vd t_r, vd tmax, vd elec, vd aux, vd pdis, vd pchg) {
  vl over = (t_p > tmax * (1 + 1e-9)) | (elec + aux > pdis * (1 + 1e-9) + 1e-9);
  vl chg = (t_r <= 0.0) & (elec + aux < -pchg);
  return ((F > 0.0) & over) | ((F < 0.0) & chg) | ((F <= 0.0) & (elec > pdis));
}

/* A group's step as bev_step gives it to sim.c's account(). */
typedef struct group_out {
  vd wf, t_m, gl, loss, inv, aux_W, aux_got, chem, bloss;
  vl clip;
} group_out;

/* sim.c account() for the group: the audit, loss bins, modes and SOC range. */
INLINE void group_book(lanes *s, int g, const step_in *in, const group_out *o) {
  double dt = in->dt, vm = in->vm;
  vd z = {0}, F = s->F[g], vdt = z + vm * dt, dtv = z + dt;
  s->aero[g] += s->f_aero[g] * vdt;
  s->roll[g] += s->f_roll[g] * vdt;
  s->grade[g] += s->f_gr[g] * vdt;
  s->kin[g] += s->f_in[g] * vdt + 0.0; /* no rotor energy in a BEV step */
  vd w = F * vdt, wp = o->wf * vdt;
  s->trac[g] += SEL(w > 0, w, z);
  s->brk[g] -= SEL(w > 0, z, w);
  s->regen[g] -= SEL(wp < 0, wp, z);
  s->batt[g] += o->chem;
  s->l_brk[g] += (o->wf - F) * vm * dt;
  s->l_gb[g] += o->gl * dt;
  s->l_mot[g] += o->loss * dt;
  s->l_inv[g] += o->inv * dt;
  s->l_aux[g] += SEL(o->aux_got < o->aux_W, SEL(o->aux_got > 0, o->aux_got, z), o->aux_W) * dt;
  s->l_bat[g] += o->bloss;
  s->dist[g] += vdt;
  s->dur[g] += dt;
  s->clips[g] += SEL(o->clip, z + 1.0, z);
  /* the mode: stop, electric (propelling), regen (t_m < 0), brake */
  vl stop = (vl){0} - (vm == 0.0), elec_m = ~stop & (F > 0.0);
  vl regen = ~stop & ~elec_m & (o->t_m < 0.0), brake = ~stop & ~elec_m & ~regen;
  s->mt[0][g] += SEL(stop, dtv, z);
  s->mt[1][g] += SEL(elec_m, dtv, z);
  s->mt[2][g] += SEL(regen, dtv, z);
  s->mt[3][g] += SEL(brake, dtv, z);
  s->me[g] += SEL(w > 0, w, z); /* w > 0 only when propelling: mode electric */
  s->dm1[g] += SEL(elec_m, dtv, z);
  s->dm0[g] += SEL(elec_m, z, dtv);
  s->smin[g] = SEL(s->soc[g] < s->smin[g], s->soc[g], s->smin[g]);
  s->smax[g] = SEL(s->soc[g] > s->smax[g], s->soc[g], s->smax[g]);
}

/* bev_step for the group: the motor's torque and point, the lanes that
 * leave, the accessories shed, the battery's step. */
INLINE void group_step(const hev__bbev *b, lanes *s, int g, const step_in *in) {
  const hev__motor_view *m = &b->m;
  double dt = in->dt, w_m = in->w_out * b->ratio, aw = fabs(w_m);
  vd F = s->F[g], aux = s->aux[g], z = {0}, ld, lc, pdis, pchg, t_p, t_r, t_out, bus_W;
  batt_bounds(&b->bt, s->soc[g], s->q[g], dt, &ld, &lc, &pdis, &pchg);
  vd tmax = aw > m->w_lim ? z : envelope(m->t_mot, m->pe_mot, z + aw);
  vd tmin = aw > m->w_lim ? z : -envelope(m->t_gen, m->pe_gen, z + aw);
  group_out o;
  o.t_m = lane_torque(b, F, in->vm, in->w_out, tmin, &t_p, &t_r, &t_out, &o.gl);
  vd elec = motor_at(m, z + w_m, grid_row_of(m, w_m), o.t_m, tmax, tmin, &o.loss, &o.inv, &o.clip);
  s->fail[g] = SEL(leaves(F, t_p, t_r, tmax, elec, aux, pdis, pchg), z + 1.0, s->fail[g]);
  vl shed = elec + aux > pdis; /* the accessories shed (bev.c) */
  vd room = pdis - elec;
  o.aux_W = SEL(shed, SEL(room > 0, room, z), aux);
  o.clip |= shed | batt_step(&b->bt, &s->soc[g], s->q[g], elec + o.aux_W, dt, ld, lc, &o.chem,
                             &o.bloss, &bus_W);
  o.wf = t_out / b->r_m, o.aux_got = bus_W - elec;
  group_book(s, g, in, &o);
}

/* road.c hev_road_load_N with its forces for a moving car (v > 0: the
 * rolling term of a rolling wheel), for every lane of group g. */
INLINE void group_demand(lanes *s, int g, const step_in *in) {
  vd z = {0};
  if (!in->moving) {
    s->F[g] = s->f_in[g] = s->f_roll[g] = s->f_aero[g] = s->f_gr[g] = z;
    s->adh[g] = z;
    return;
  }
  double v = in->vm, c = in->cos_g;
  vd inertia = s->m_eff[g] * in->a;
  vd va = v + s->wind[g], aero = s->aero1[g] * v + s->aero2[g] * va * vabs(va);
  vd gr = s->mg[g] * in->sin_g;
  vd roll = c * (s->roll0[g] + s->roll2[g] * v * v);
  vd F = inertia + roll + aero + gr;
  s->F[g] = F, s->f_in[g] = inertia, s->f_roll[g] = roll, s->f_aero[g] = aero, s->f_gr[g] = gr;
  s->adh[g] = SEL(vabs(F) < s->adh_min[g], z, z + 1.0);
}

INLINE void demand_lanes(lanes *s, const step_in *in) {
  for (int g = 0; g < NG; g++) group_demand(s, g, in);
}

INLINE void step_lanes(const hev__bbev *b, lanes *s, const step_in *in) {
  for (int g = 0; g < NG; g++) group_step(b, s, g, in);
}

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define BBEV_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2")
static void demand_lanes_avx2(lanes *s, const step_in *in) { demand_lanes(s, in); }
static void step_lanes_avx2(const hev__bbev *b, lanes *s, const step_in *in) {
  step_lanes(b, s, in);
}
#pragma GCC pop_options
#endif

static void demand_lanes_portable(lanes *s, const step_in *in) { demand_lanes(s, in); }
static void step_lanes_portable(const hev__bbev *b, lanes *s, const step_in *in) {
  step_lanes(b, s, in);
}

static void demand_run(const hev__bbev *b, lanes *s, const step_in *in) {
#ifdef BBEV_AVX2
  if (b->avx2) {
    demand_lanes_avx2(s, in);
    return;
  }
#endif
  demand_lanes_portable(s, in);
}

static void step_run(const hev__bbev *b, lanes *s, const step_in *in) {
#ifdef BBEV_AVX2
  if (b->avx2) {
    step_lanes_avx2(b, s, in);
    return;
  }
#endif
  step_lanes_portable(b, s, in);
}

/* ---- the demand (sim.c make_demand, adhesion_binds' test) ---- */

/* sim.c beyond_adhesion for the lane's road: 1 if the tyres would bound the
 * step (the scalar run then solves for the speed: the lane leaves). */
static int beyond_adhesion(const hev_road *r, double F, double vm, double grade) {
  if (fabs(F) < 0.2 * r->mu_peak * r->mg_N) return 0;
  if (F < 0) return -F > r->mu_peak * r->mg_N / sqrt(1.0 + grade * grade) * (1 + 1e-9);
  double lim;
  hev_road_traction_limit_N(r, vm, grade, r->mu_peak, &lim, NULL);
  return F > lim * (1 + 1e-9);
}

/* The step's demand in every lane; a lane whose wheel force the cheap
 * bound does not clear is tested in full (rare: hard accelerations). */
static void demand(const hev__bbev *b, const hev__bbev_lane *ln, lanes *s, int n,
                   const step_in *in, double grade) {
  demand_run(b, s, in);
  int some = 0;
  for (int g = 0; g < NG; g++) some |= any((vl)s->adh[g]);
  for (int l = 0; some && l < n; l++)
    if (AT(s->adh, l) != 0.0 && beyond_adhesion(&ln[l].road, AT(s->F, l), in->vm, grade))
      AT(s->fail, l) = 1.0;
}

/* road.c grade_trig */
static void grade_trig(double grade, double *c, double *s) {
  if (grade == 0.0) {
    *c = 1.0, *s = grade;
    return;
  }
  *c = 1.0 / sqrt(1.0 + grade * grade);
  *s = grade * *c;
}

/* ---- runs ---- */

/* hev_sim_init's start: the battery at soc0 (hev_battery_reset's clamp). */
static void lanes_reset(const hev__bbev *b, const hev__bbev_lane *ln, int n, double soc0,
                        lanes *s) {
  memset(s, 0, sizeof *s);
  double soc = soc0 < 0 ? 0 : soc0 > 1 ? 1 : soc0;
  if (isnan(soc0)) soc = b->bt.soc_init;
  for (int l = 0; l < NL; l++) {
    AT(s->soc, l) = soc;
    AT(s->aux, l) = ln[l < n ? l : 0].aux_W;
    AT(s->q, l) = ln[l < n ? l : 0].q_As;
    const hev_road *r = &ln[l < n ? l : 0].road; /* spare lanes repeat lane 0 */
    AT(s->m_eff, l) = r->m_eff_kg, AT(s->roll0, l) = r->roll0_N;
    AT(s->roll2, l) = r->roll2_Ns2pm2, AT(s->aero1, l) = r->aero1_Nspm;
    AT(s->aero2, l) = r->aero2_Ns2pm2, AT(s->wind, l) = r->wind_mps, AT(s->mg, l) = r->mg_N;
    AT(s->adh_min, l) = 0.2 * r->mu_peak * r->mg_N;
    AT(s->smin, l) = AT(s->smax, l) = soc0;
    AT(s->fail, l) = l < n && !(AT(s->aux, l) >= 0); /* regeneration's test assumes aux >= 0 */
  }
}

/* A cycle the lanes can follow: every step forward in time, speeds >= 0. */
static int cycle_ok(const hev_cycle *c) {
  for (int k = 1; k < c->n; k++) {
    double dt = c->time_s[k] - c->time_s[k - 1];
    if (!(dt > 0 && isfinite(dt)) || !(c->speed_mps[k] >= 0)) return 0;
  }
  return c->n >= 2 && c->speed_mps[0] >= 0;
}

/* Lane l's sums into a summary, finished as hev_sim_summary does. */
static void lane_summary(const hev__bbev *b, const lanes *s, int l, int steps, double soc0,
                         const hev_cycle *c, double cycle_m, hev_summary *out) {
  static const int modes[4] = {HEV_MODE_STOP, HEV_MODE_ELECTRIC, HEV_MODE_REGEN, HEV_MODE_BRAKE};
  memset(out, 0, sizeof *out);
  hev_audit *a = &out->audit;
  a->battery_J = AT(s->batt, l), a->aero_J = AT(s->aero, l), a->rolling_J = AT(s->roll, l);
  a->grade_J = AT(s->grade, l), a->kinetic_J = AT(s->kin, l), a->traction_J = AT(s->trac, l);
  a->braking_J = AT(s->brk, l), a->regen_J = AT(s->regen, l);
  a->loss_J[HEV_LOSS_BRAKES] = AT(s->l_brk, l), a->loss_J[HEV_LOSS_GEARBOX] = AT(s->l_gb, l);
  a->loss_J[HEV_LOSS_MOTOR] = AT(s->l_mot, l), a->loss_J[HEV_LOSS_INVERTER] = AT(s->l_inv, l);
  a->loss_J[HEV_LOSS_AUX] = AT(s->l_aux, l), a->loss_J[HEV_LOSS_BATTERY] = AT(s->l_bat, l);
  out->distance_m = AT(s->dist, l), out->duration_s = AT(s->dur, l), out->steps = steps;
  out->clipped_steps = (int)AT(s->clips, l);
  for (int k = 0; k < 4; k++) out->mode_time_s[modes[k]] = AT(s->mt[k], l);
  out->mode_energy_J[HEV_MODE_ELECTRIC] = AT(s->me, l);
  out->drive_mode_time_s[0] = AT(s->dm0, l), out->drive_mode_time_s[1] = AT(s->dm1, l);
  out->soc_initial = soc0, out->soc_min = AT(s->smin, l), out->soc_max = AT(s->smax, l);
  out->cycle_distance_m = cycle_m;
  hev_summary_finish(out, b->v, c->name, 0.0, steps ? AT(s->soc, l) : soc0, 0.0);
}

void hev__bbev_run(hev__bbev *b, const hev__bbev_lane *lanes_in, int n, const hev_cycle *c,
                   hev_summary *sum, int *ok) {
  lanes *s = b->s;
  if (n > NL) n = NL;
  for (int l = 0; l < n; l++) ok[l] = 0;
  if (n <= 0 || !c || !cycle_ok(c)) return;
  double soc0 = b->v->battery.soc_init;
  lanes_reset(b, lanes_in, n, soc0, s);
  const double *t = c->time_s, *v = c->speed_mps, *g = c->grade;
  for (int k = 1; k < c->n; k++) { /* sim.c hev_sim_step's demand on the trace */
    step_in in = {.dt = t[k] - t[k - 1], .vm = 0.5 * (v[k - 1] + v[k])};
    double grade = 0.5 * (g[k - 1] + g[k]);
    in.w_out = in.vm / b->r_m, in.a = (v[k] - v[k - 1]) / in.dt;
    in.moving = !(v[k - 1] == 0.0 && v[k] == 0.0);
    grade_trig(grade, &in.cos_g, &in.sin_g);
    demand(b, lanes_in, s, n, &in, grade);
    step_run(b, s, &in);
  }
  if (c != b->dist_c) { /* its distance as sim.c's cycle_distance_m sums it, once */
    hev_cycle_stats cs;
    hev_cycle_stats_compute(c, &cs);
    b->dist_c = c, b->dist_m = cs.distance_m;
  }
  for (int l = 0; l < n; l++) {
    ok[l] = AT(s->fail, l) == 0.0;
    if (ok[l]) lane_summary(b, s, l, c->n - 1, soc0, c, b->dist_m, &sum[l]);
  }
}

/* ---- the batch ---- */

/* What the lanes cover (batch_bev.h); the reason in e otherwise. */
static int covered(const hev_vehicle_params *v, hev_err *e) {
  const char *why = NULL;
  if (v->info.architecture != HEV_ARCH_BEV) why = "not a BEV";
  else if (v->present[HEV_SEC_ENGINE] || v->present[HEV_SEC_DCDC] || v->present[HEV_SEC_ULTRACAP] ||
           v->present[HEV_SEC_HYBRID_STORE] || v->present[HEV_SEC_FLYWHEEL] ||
           v->present[HEV_SEC_FLYWHEEL_STORE])
    why = "an engine, converter or store";
  else if (v->gearbox.type == HEV_GEARBOX_CVT || v->gearbox.efficiency_map.nx > 0)
    why = "a CVT or a gearbox efficiency map";
  else if (v->motor.power_cont_W > 0) why = "a motor thermal rating";
  else if (!(v->body.wheel_radius_m > 0)) why = "no wheel radius";
  return why ? hev_error_set(e, HEV_EUNSUP, "batched BEV lanes: %s", why) : HEV_OK;
}

static int views(hev__bbev *b, const hev_vehicle_params *v, hev_err *e) {
  hev_gearbox *gb;
  int rc = hev_gearbox_new(&v->gearbox, &gb, e);
  if (rc) return rc;
  b->ratio = hev_gearbox_ratio(gb, 1);
  hev_gearbox_free(gb);
  b->eta = v->gearbox.efficiency, b->spin_Nm = v->gearbox.spin_Nm;
  b->spin_k = v->gearbox.spin_Nm_per_radps;
  rc = hev_motor_new(&v->motor, &b->mot, e);
  if (!rc) rc = hev_battery_new(&v->battery, &b->batt, e);
  if (rc) return rc;
  /* a lane's capacity is its battery.capacity_As: battery.c takes it as given */
  if (!hev__motor_view_of(b->mot, &b->m) || !hev__battery_view_of(b->batt, &b->bt) ||
      !(b->bt.e_V > 0) || b->bt.q_As != v->battery.capacity_As)
    return hev_error_set(e, HEV_EUNSUP,
                         "batched BEV lanes: a DC motor, or a battery other than rint with "
                         "constant OCV > 0 and R0, no Peukert or thermal model");
  return HEV_OK;
}

static int avx2_chosen(void) {
#ifdef BBEV_AVX2
  return __builtin_cpu_supports("avx2");
#else
  return 0;
#endif
}

int hev__bbev_new(const hev_vehicle_params *v, hev__bbev **out, hev_err *e) {
  *out = NULL;
  int rc = covered(v, e);
  if (rc) return rc;
  hev__bbev *b = calloc(1, sizeof *b);
  if (b) b->s = aligned_alloc(64, (sizeof(lanes) + 63) / 64 * 64);
  if (!b || !b->s) {
    hev__bbev_free(b);
    return hev_error_set(e, HEV_ENOMEM, "out of memory");
  }
  b->v = v;
  b->regen_f = v->control.regen_fraction, b->regen_v_min = v->control.regen_speed_min_mps;
  b->r_m = v->body.wheel_radius_m;
  b->avx2 = avx2_chosen();
  rc = views(b, v, e);
  if (rc) {
    hev__bbev_free(b);
    return rc;
  }
  *out = b;
  return HEV_OK;
}

void hev__bbev_free(hev__bbev *b) {
  if (!b) return;
  hev_motor_free(b->mot);
  hev_battery_free(b->batt);
  free(b->s);
  free(b);
}

void hev__bbev_set_portable(hev__bbev *b, int portable) { b->avx2 = !portable && avx2_chosen(); }
