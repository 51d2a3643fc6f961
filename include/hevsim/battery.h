/* Traction battery: a pack of identical cells (series x parallel) with a choice
 * of equivalent-circuit models (Rint, Thevenin 1-RC and 2-RC, Shepherd and the
 * modified Shepherd of Tremblay & Dessaint 2009), coulomb counting with
 * coulombic efficiency and Peukert's rate effect, SOC / current / voltage /
 * power limits and an optional lumped thermal model.
 *
 * Sign: current > 0 discharges, terminal power > 0 is delivered by the pack.
 * Parameters are per cell unless a key says "pack"; the pack scales them:
 * voltage x cells_series, current and capacity x cells_parallel, resistance
 * x cells_series / cells_parallel, capacitance x cells_parallel / cells_series. */
#ifndef HEVSIM_BATTERY_H
#define HEVSIM_BATTERY_H

#include "hevsim/error.h"
#include "hevsim/schema.h"
#include "hevsim/table.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Models (the ENUM `model`). */
typedef enum hev_battery_model_id {
  HEV_BATT_RINT,             /* V = E(SOC) - R0 I (Mi's lecture notes (energy storage)) */
  HEV_BATT_THEVENIN1,        /* V = E(SOC) - R0 I - V1 (Minh et al. 2022 and the 2018 regression paper) */
  HEV_BATT_THEVENIN2,        /* V = E(SOC) - R0 I - V1 - V2 */
  HEV_BATT_SHEPHERD,         /* V = E0 - R I - K Q/(Q - it) I + A exp(-B it) */
  HEV_BATT_SHEPHERD_MODIFIED /* Tremblay & Dessaint 2009 (see battery.c) */
} hev_battery_model_id;

/* Parameters (SI; file keys and units in hev_battery_schema). A constant
 * (ocv_V, r0_ohm, r1_ohm, ...) is used when its table is empty (n == 0). */
typedef struct hev_battery_params {
  int model;                 /* hev_battery_model_id */
  int cells_series, cells_parallel;
  double capacity_As;        /* cell, rated at the Peukert rated rate */
  double ocv_V;              /* cell OCV; E0 for the Shepherd models */
  double r0_ohm;             /* cell series resistance (R of Shepherd) */
  double r1_ohm, c1_F, r2_ohm, c2_F; /* Thevenin RC branches, cell */
  hev_table1 ocv, r0, r1, c1, r2, c2; /* against SOC (0..1), cell */
  double nominal_V;          /* cell, for energy_J; NAN = mean OCV over SOC */
  double soc_init, soc_min, soc_max;
  double coulombic_eff;      /* on charge, (0, 1] */
  double charger_efficiency; /* wall AC -> stored energy (plug-in charging) */
  int plug_in;               /* a hybrid's pack charges from the grid (plug-in hybrid): the
                                charge-depleting tests and the label's plug-in values */
  double peukert_k;          /* >= 1; 1 = no rate effect */
  double peukert_rate_s;     /* hours of the rated discharge (C/20: 20 h), s */
  double i_max_discharge_A, i_max_charge_A; /* cell; 0 = no limit */
  double v_min_V, v_max_V;   /* cell terminal; 0 = no limit */
  double p_max_discharge_W, p_max_charge_W; /* pack terminal; 0 = no limit */
  double r0_arrhenius_K;     /* Ea/R_gas of R0(T) = R0 exp(Ea/R (1/T - 1/T_ref)); 0 = off */
  double t_ref_K;
  int thermal;               /* 1: lumped thermal model on */
  double thermal_mass_kg;    /* pack */
  double cp_JpkgK;
  double ha_WpK;             /* pack convection h A to ambient */
  double t_ambient_K, t_init_K;
  /* Shepherd models. */
  double k_pol_ohm;          /* K, polarisation constant, V/Ah read as ohm (Tremblay) */
  double a_exp_V;            /* A, exponential zone amplitude */
  double b_exp_perAs;        /* B, exponential zone inverse capacity, 1/(A s) */
  int exp_dynamic;           /* modified: 1 = lead-acid hysteresis Exp(t) state */
  double filter_tau_s;       /* modified: time constant of the filtered current i* */
  /* Shepherd models from three points of a datasheet discharge curve
   * (cell; fit_v_full_V 0 = not given): E0, K, A, B are computed from them
   * (hev_battery_params_fit) instead of being given. The charges and the
   * current are shares of the capacity, so the points follow capacity_As. */
  double fit_v_full_V, fit_v_exp_V, fit_v_nom_V; /* full, end of exponential zone, end of nominal zone */
  double fit_q_exp_frac, fit_q_nom_frac;         /* charge drawn at those two points / capacity */
  double fit_c_rate_perh;                        /* discharge current of the curve / capacity, 1/h */
  /* Pack mass from the pack's rating (vehicle.h hev_vehicle_pack_mass_kg):
   * 0 = off, body.mass_kg is the whole vehicle. */
  double specific_energy_Jpkg; /* pack energy per kg */
  double specific_power_Wpkg;  /* pack p_max_discharge per kg */
} hev_battery_params;

extern const hev_schema hev_battery_schema; /* section "battery" */

/* Defaults of every field (tables empty); required fields are NAN. */
void hev_battery_params_default(hev_battery_params *p);

/* Checks beyond single-field ranges (tables valid and OCV strictly increasing
 * in SOC, SOC window, efficiencies in (0, 1], what each model needs). The
 * tables are prepared on a private copy; _new prepares its own copy.
 * Messages name the key as "battery.key". Returns HEV_OK or HEV_EINVAL. */
int hev_battery_params_check(const hev_battery_params *p, hev_err *e);

/* Shepherd parameters from a discharge curve (Tremblay, Dessaint & Dekkiche
 * 2007, IEEE VPPC, "A generic battery model for the dynamic simulation of
 * hybrid electric vehicles", with the polarisation term of the model fitted).
 * At a steady discharge current i the cell voltage is
 *   V(it) = E0 - R i - K Q/(Q - it) (m it + i) + A exp(-B it),
 * m = 1 for the modified model (Tremblay & Dessaint 2009), 0 for Shepherd's.
 * B = 3/Q_exp (the exponential zone has decayed to e^-3 at its end); K and A
 * solve V(Q_exp) = V_exp and V(Q_nom) = V_nom exactly (two linear equations),
 * and E0 = V_full + R i + K i - A makes V(0) = V_full. Charges in A s, the
 * it term in A h (K is V/Ah there and ohm in the i term, the same number).
 * Needs 0 < q_exp < q_nom < q, v_full > v_exp > v_nom > 0, i > 0, r >= 0;
 * HEV_EINVAL (naming the battery key) if not, or if the points give
 * K < 0 or A < 0 (no Shepherd curve passes through them). */
typedef struct hev_shepherd_fit {
  double e0_V, k_ohm, a_V, b_perAs;
} hev_shepherd_fit;
int hev_battery_shepherd_fit(double v_full_V, double v_exp_V, double q_exp_As, double v_nom_V,
                             double q_nom_As, double q_As, double r_ohm, double i_A, int modified,
                             hev_shepherd_fit *out, hev_err *e);

/* If p is a Shepherd model with the fit_* points given (fit_v_full_V > 0):
 * refuse ocv_V, k_pol_ohm, a_exp_V and b_exp_per_Ah given beside them, then
 * fill them from hev_battery_shepherd_fit. Otherwise nothing. _new and
 * _params_check call it on their copies. Returns HEV_OK or HEV_EINVAL. */
int hev_battery_params_fit(hev_battery_params *p, hev_err *e);

/* Cell voltage for the energy rating: nominal_V if given, else the fit's
 * v_nom (fitted Shepherd), else ocv_V (NAN for an OCV table). */
double hev_battery_params_cell_V(const hev_battery_params *p);

typedef struct hev_battery hev_battery;

/* Make a battery at soc_init. The caller frees it with hev_battery_free. */
int hev_battery_new(const hev_battery_params *p, hev_battery **out, hev_err *e);
void hev_battery_free(hev_battery *b); /* NULL is fine */

/* SOC (clamped to [0, 1]), RC voltages and filters to 0, temperature to t_init,
 * SOD to 0. */
void hev_battery_reset(hev_battery *b, double soc);

double hev_battery_soc(const hev_battery *b);
/* Depth of discharge, 1 - SOC (Mi's lecture notes (energy storage), as a fraction). */
double hev_battery_dod(const hev_battery *b);
/* State of discharge: net charge drawn since reset (charge counted with the
 * coulombic efficiency, discharge with the Peukert factor), pack, A s. */
double hev_battery_sod_As(const hev_battery *b);
double hev_battery_capacity_As(const hev_battery *b); /* pack, rated */
double hev_battery_energy_J(const hev_battery *b);    /* pack, capacity x nominal V */
double hev_battery_ocv_V(const hev_battery *b);       /* pack OCV now */
double hev_battery_temp_K(const hev_battery *b);
/* Voltage of RC branch k (0 or 1) of the pack now: Thevenin V1, V2; modified
 * Shepherd Kp i* (k = 0); 0 otherwise. */
double hev_battery_rc_V(const hev_battery *b, int k);
/* Pack resistance at zero time (R0 at the present SOC and temperature), ohm. */
double hev_battery_r0_ohm(const hev_battery *b);

/* Terminal power limits for the next dt from the present state (both >= 0),
 * honouring the SOC window, current, voltage and power limits. */
void hev_battery_limits(const hev_battery *b, double dt_s, double *max_discharge_W,
                        double *max_charge_W);
/* One direction of hev_battery_limits (the same numbers, half the work). */
double hev_battery_max_discharge_W(const hev_battery *b, double dt_s);
double hev_battery_max_charge_W(const hev_battery *b, double dt_s);

typedef struct hev_battery_out {
  double power_W;   /* terminal power delivered (>0 discharge), mean over the step */
  double current_A; /* pack, constant over the step */
  double voltage_V; /* pack terminal, mean over the step (power_W = voltage_V current_A) */
  double ocv_V;     /* pack OCV at the start of the step */
  double soc;       /* at the end of the step */
  double temp_K;    /* at the end of the step */
  double chem_J;    /* energy drawn from chemical storage: Voc I dt (x eta on charge) */
  double loss_J;    /* heat: ohmic (R0 and RC resistors) + coulombic */
  double cap_dJ;    /* change of energy held in the RC capacitors */
  int clipped;      /* 1 if the request was beyond a limit and was clipped */
} hev_battery_out;

/* Apply a terminal power for dt: the current solves P = E I - R I^2 over the
 * step. chem_J == power_W dt + loss_J + cap_dJ to round-off. Returns HEV_OK,
 * or HEV_ELIMIT when clipped (the state is advanced with the clipped power),
 * or HEV_EINVAL for dt <= 0 or a non-finite request (state untouched). */
int hev_battery_step_power(hev_battery *b, double power_W, double dt_s, hev_battery_out *out);
int hev_battery_step_current(hev_battery *b, double current_A, double dt_s,
                             hev_battery_out *out);

#ifdef __cplusplus
}
#endif

#endif
