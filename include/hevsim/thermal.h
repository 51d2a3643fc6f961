/* Lumped engine thermal model for the test procedures (procedure.h): one
 * heat capacity for block, coolant and oil, warmed by a share of the
 * engine's losses, cooled to ambient through h A (key-off soak: the
 * exponential solution) and held at the thermostat by the radiator. A cold
 * engine has more friction (oil viscosity: (ratio - 1) x the Barnes-Moss
 * friction of its displacement, whatever its hot friction table), so the
 * same brake torque costs more fuel; a cold catalyst costs extra fuel for light-off (spark retard,
 * enrichment) after a cold start. Both are booked as their own energy bins.
 *
 * Defaults are scaled from the engine's displacement (thermal.c names the sources);
 * the friction ratio and the catalyst energy are the two global parameters
 * calibrated on the bag data of ../shared/validation (docs/procedures.md). */
#ifndef HEVSIM_THERMAL_H
#define HEVSIM_THERMAL_H

#include "hevsim/cabin.h"
#include "hevsim/engine.h"
#include "hevsim/error.h"
#include "hevsim/schema.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Parameters (section "thermal" of a vehicle file; SI inside). */
typedef struct hev_thermal_params {
  int engine_model;              /* 1: engine warm-up model on; 0: always hot */
  double heat_capacity_JpK;      /* block + coolant + oil; 0 = per_L x displacement */
  double heat_capacity_per_L_JpK; /* scaling of the default, J/K per m^3 of displacement */
  double heat_fraction;          /* share of the engine's loss (fuel - brake) into the block */
  double thermostat_K;           /* coolant held here once warm */
  double soak_tau_s;             /* key-off cooling time constant C / (h A) */
  double friction_ratio_20C;     /* friction at 20 C over friction at the thermostat */
  double catalyst_J_per_m3;      /* extra fuel for light-off from 20 C, per m^3 displacement */
  double catalyst_time_s;        /* spent over the first seconds after the start */
  double catalyst_lightoff_K;    /* catalyst needs no heating above this */
  double catalyst_hot_K;         /* catalyst temperature once lit */
  double catalyst_tau_s;         /* catalyst cooling time constant during a soak */
  double hybrid_warmup_K;        /* hybrids hold the engine on (idling) below this coolant temperature */
  double hybrid_cat_heat_s;      /* hybrids: catalyst heating after a start from 20 C (0: none) */
  double hybrid_cat_heat_radps;  /* hybrids: engine speed while heating the catalyst */
  double hybrid_heat_ambient_K;  /* hybrids: below this ambient the engine is held on for cabin heat */
  /* Cabin climate (SC03 air conditioning, cold-FTP heating). */
  double ac_power_W;             /* > 0: constant compressor power at 35 C; 0 = the cabin model */
  double ac_cop;                 /* cooling capacity over compressor input */
  double heater_power_W;         /* cold FTP: heater capacity into the cabin, reference car */
  double heater_cop;             /* electric heating (BEV): heat over electricity */
  double ptc_heater_W;           /* engine vehicles: supplemental electric (PTC) air heater, heat = electricity */
  double ptc_coolant_max_K;      /* the PTC is switched off at and above this coolant temperature */
  double blower_power_W;         /* fan, electric, whenever climate control runs */
  /* SC03 and cold-FTP cabin (cabin.h), of a car of cabin_reference_mass_kg */
  double cabin_heat_capacity_JpK, cabin_ua_WpK, cabin_solar_area_m2, cabin_fresh_air_kgps;
  double cabin_occupant_W, cabin_setpoint_K, ac_cooling_max_W, ac_coil_K;
  double cabin_reference_mass_kg; /* 0: the cabin values unscaled */
  /* Cold transmission (stepped gearboxes; hev_thermal_gearbox_advance) */
  int gearbox_model;             /* 1: the gearbox warms from the start temperature */
  double gearbox_heat_capacity_JpK; /* 0 = CO2MPAS's rule from the engine's rated power */
  double gearbox_cold_spin_Nm;   /* spin loss added at and below the cold reference */
  double gearbox_cold_spin_Nm_per_radps;
  double gearbox_cold_efficiency; /* torque efficiency cold over hot */
  double gearbox_warmer_WpK;     /* oil-to-coolant heat exchanger, W per K of coolant - oil; 0 = none */
} hev_thermal_params;

extern const hev_schema hev_thermal_schema; /* section "thermal" */

void hev_thermal_params_default(hev_thermal_params *p);
int hev_thermal_params_check(const hev_thermal_params *p, hev_err *e);

/* The cabin model's parameters from the thermal section for a vehicle of
 * test mass mass_kg: the reference car's heat capacity x s, UA, glazing
 * and evaporator capacity x s^(2/3), s = mass_kg / cabin_reference_mass_kg
 * (geometric similarity; s = 1 with cabin_reference_mass_kg 0). */
double hev_thermal_cabin_scale(const hev_thermal_params *p, double mass_kg);
void hev_thermal_cabin(const hev_thermal_params *p, double mass_kg, hev_cabin_params *c);
/* The cold FTP's heater capacity for that vehicle: heater_kW x s^(2/3), W. */
double hev_thermal_heater_W(const hev_thermal_params *p, double mass_kg);

/* A supplemental electric (PTC) heater in the air stream after the heater
 * core (engine vehicles): of the heat the cabin asks for (q, W, what
 * hev_cabin_heat_advance gave with coolant_W + ptc_avail_W available), the
 * coolant gives what it can (coolant_W, free heat) and the PTC the rest; its
 * share, W (resistive: electricity = heat). */
double hev_thermal_ptc_share_W(double q_W, double coolant_W);
/* The PTC's capacity available at this coolant temperature: ptc_heater_kW
 * below ptc_coolant_max_K, 0 at and above it. */
double hev_thermal_ptc_avail_W(const hev_thermal_params *p, double coolant_K);

/* Coldest and hottest ambient the models represent (-40 C .. 50 C). */
#define HEV_THERMAL_AMBIENT_MIN_K 233.15
#define HEV_THERMAL_AMBIENT_MAX_K 323.15

/* The engine's thermal state. */
typedef struct hev_thermal_state {
  double engine_K;      /* block / coolant */
  double catalyst_K;
  double ambient_K;
  double since_start_s; /* time driven since the last key-on */
  double catalyst_left_J; /* light-off fuel still to be spent */
  double gearbox_K;     /* transmission oil (gearbox_model) */
} hev_thermal_state;

/* The resolved model: parameters with the scaled defaults filled in, and
 * the engine (for friction torque and marginal fuel), kept by reference. */
typedef struct hev_thermal {
  hev_thermal_params p;
  const hev_engine *engine; /* NULL: no engine (the model does nothing) */
  double displacement_m3; /* the engine's (given or derived) */
} hev_thermal;

/* Resolve defaults against the engine (NULL for vehicles without one). */
void hev_thermal_init(hev_thermal *m, const hev_thermal_params *p, const hev_engine *engine);

/* Everything at ambient (a cold start after an overnight soak). */
void hev_thermal_cold(const hev_thermal *m, double ambient_K, hev_thermal_state *s);
/* Fully warm: engine at the thermostat, catalyst lit (a hot run). */
void hev_thermal_hot(const hev_thermal *m, double ambient_K, hev_thermal_state *s);

/* Key-on after a soak: the catalyst's light-off fuel from its temperature. */
void hev_thermal_key_on(const hev_thermal *m, hev_thermal_state *s);

/* Key-off soak of `t_s` seconds: the exact solution of C dT/dt = -hA (T - T_amb)
 * for the engine and the catalyst. */
void hev_thermal_soak(const hev_thermal *m, hev_thermal_state *s, double t_s);

/* What one step of driving adds. */
typedef struct hev_thermal_step {
  double friction_fuel_J;  /* extra fuel for the extra (cold) friction */
  double catalyst_fuel_J;  /* light-off fuel spent this step */
  double heat_in_J, heat_out_J; /* into the block; to ambient and radiator */
} hev_thermal_step;

/* Share of the heater's capacity the coolant can give: nothing below 30 C,
 * all of it from 60 C (HEV_THERMAL_HEATER_FULL_K), linear between. */
#define HEV_THERMAL_HEATER_FULL_K 333.15
double hev_thermal_heater_share(const hev_thermal_state *s);

/* One step of dt_s with the engine at omega/torque (brake), on/off, with
 * `fuel_W` its fuel power from the map (hot) and `cabin_heat_W` drawn from
 * the coolant for the cabin (the caller limits it by hev_thermal_heater_share). Updates s; fills out. A model that is off, or
 * with no engine, adds nothing. */
void hev_thermal_advance(const hev_thermal *m, hev_thermal_state *s, double dt_s, int engine_on,
                         double omega_radps, double torque_Nm, double fuel_W,
                         double cabin_heat_W, hev_thermal_step *out);

/* Fuel of the engine held on at idle for warm-up (a hybrid whose controller
 * would have stopped it) over dt_s, with its cold friction: the idle fuel
 * (*idle_J) and the cold-friction extra are returned, the heat warms the block. */
void hev_thermal_idle(const hev_thermal *m, hev_thermal_state *s, double dt_s, double cabin_heat_W,
                      double *idle_J, hev_thermal_step *out);

/* The same at engine speed w_radps (a hybrid's catalyst heating: no brake
 * torque at a raised idle). */
void hev_thermal_idle_at(const hev_thermal *m, hev_thermal_state *s, double dt_s, double w_radps,
                         double cabin_heat_W, double *idle_J, hev_thermal_step *out);

/* A hybrid's catalyst heating window after a key-on, s: hybrid_catalyst_heating_s
 * x (light-off - T_cat) / (light-off - 20 C), 0 for a lit catalyst, a model
 * that is off or no engine. */
double hev_thermal_catalyst_heating_s(const hev_thermal *m, const hev_thermal_state *s);

/* Cold transmission (the EU JRC's CO2MPAS gearbox model, co2mpas/defaults.py
 * and gear_box/__init__.py): the input torque interpolated linearly between
 * the cold constants at and below HEV_THERMAL_GEARBOX_COLD_K and the hot ones
 * at and above HEV_THERMAL_GEARBOX_HOT_K (CO2MPAS's
 * gear_box_temperature_references, 40 and 80 C); the oil warmed by the
 * gearbox's own loss over its heat capacity up to the thermostat less 5 K
 * (calculate_gear_box_temperatures), where it stays; cooled in a soak as
 * the engine (soak_tau_h). */
#define HEV_THERMAL_GEARBOX_COLD_K 313.15
#define HEV_THERMAL_GEARBOX_HOT_K 353.15
/* Share of the cold constants at oil temperature T: 1 at and below the
 * cold reference, 0 at and above the hot one, linear between. */
double hev_thermal_gearbox_cold_share(double T_K);
/* One step of dt_s of a stepped gearbox: the hot model's input speed w_in,
 * input power p_in_W (> 0: the engine drives) and loss loss_W (the
 * gearbox bin), its hot torque efficiency eta_hot, and the engine at
 * omega/torque with fuel_W. The cold gearbox takes
 * x (p_in (1/f - 1) + w_in (a + b w_in) / (f eta_hot)) more at its input
 * (x the cold share, f gearbox_cold_efficiency, a + b w the cold spin),
 * which the engine gives at its marginal fuel (as the cold friction); the
 * oil takes loss_W plus that, and with gearbox_warmer_WpK > 0 and the engine
 * turning (omega > 0) tends to the coolant (s->engine_K) as
 * exp(-UA dt / C), the oil-to-coolant heat exchanger. Returns the extra fuel, J (0 with the model
 * off, no engine, the engine not fuelled or not driving). */
/* The cold gearbox's extra input power at the oil temperature s->gearbox_K
 * (the formula of hev_thermal_gearbox_advance), W: 0 when warm, with the
 * model off or the gearbox not driven (p_in_W <= 0). */
double hev_thermal_gearbox_extra_W(const hev_thermal *m, const hev_thermal_state *s,
                                   double w_in_radps, double p_in_W, double eta_hot);
double hev_thermal_gearbox_advance(const hev_thermal *m, hev_thermal_state *s, double dt_s,
                                   double w_in_radps, double p_in_W, double loss_W,
                                   double eta_hot, double omega_radps, double torque_Nm,
                                   double fuel_W);

/* Friction at engine temperature T over friction hot (>= 1 below the
 * thermostat, exactly 1 at and above it). */
double hev_thermal_friction_ratio(const hev_thermal *m, double T_K);

#ifdef __cplusplus
}
#endif

#endif
