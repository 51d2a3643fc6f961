/* Lumped engine thermal model: warm-up from ambient, cold friction and
 * catalyst light-off fuel, soak cooling, cabin climate parameters. */
#include "hevsim/thermal.h"

#include "hevsim/units.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define OFF(f) offsetof(hev_thermal_params, f)
#define REAL(k, f, sc, lo, hi, d, u, h)                                                    \
  {.key = k, .type = HEV_P_REAL, .offset = OFF(f), .scale = sc, .min = lo, .max = hi,     \
   .def = d, .unit = u, .help = h}

#define T20_K 293.15

static const hev_param params[] = {
    {.key = "engine_model", .type = HEV_P_BOOL, .offset = OFF(engine_model), .scale = 1, .def = 1,
     .unit = "", .help = "engine warm-up model in the test procedures (0: every phase starts hot)"},
    /* A 2.0 L, 115 kW engine: ~110 kg of iron and aluminium (c ~0.6 kJ/(kg K),
       ~66 kJ/K), ~7 L coolant (~25 kJ/K), ~4.5 L oil (~8 kJ/K): ~100 kJ/K in all,
       about half of it in the loop that warms before the thermostat opens
       (Heywood, Internal Combustion Engine Fundamentals, ch. 12): 26 kJ/K per litre
       of displacement (the engine's displacement_L, or the one it derives from
       its peak torque). */
    REAL("heat_capacity_kJ_per_K", heat_capacity_JpK, 1e3, 0, 1e4, 0, "kJ/K",
         "engine block + coolant + oil heat capacity; 0 = heat_capacity_per_L x displacement"),
    REAL("heat_capacity_per_L_kJ_per_K", heat_capacity_per_L_JpK, 1e6, 0.5, 500, 26, "kJ/(K*L)",
         "default heat capacity per litre of displacement"),
    /* Heat to coolant and oil is 25-35 % of the fuel energy at part load
       (Heywood ch. 12), i.e. ~40 % of the losses when the brake efficiency is ~25 %. */
    REAL("heat_fraction", heat_fraction, 1, 0, 1, 0.40, "",
         "share of the engine's loss (fuel - brake) that heats block and coolant"),
    REAL("thermostat_K", thermostat_K, 1, 313.15, 393.15, 363.15, "K",
         "coolant temperature held by the thermostat once warm"),
    /* Coolant of a parked car falls from ~90 C to ~50 C in about 2 h at 20 C:
       tau = 2 h / ln(70/30) = 2.4 h. */
    REAL("soak_tau_h", soak_tau_s, 3600, 0.05, 48, 2.4, "h",
         "engine cooling time constant C / (h A), key off"),
    /* Motored friction of a cold engine is 1.5-2.5 x the hot value at 20 C
       (oil viscosity; Heywood ch. 13); calibrated to 1.9 on the bag 1 / bag 3
       data of ../shared/validation (docs/procedures.md). The ratio applies to
       the displacement's Barnes-Moss friction (cold_reference_Nm), not to
       the engine's own friction table. */
    REAL("friction_ratio_20C", friction_ratio_20C, 1, 1, 5, 1.9, "",
         "engine friction at 20 C over friction at the thermostat (exponential in T; of the displacement's Barnes-Moss FMEP)"),
    /* Calibrated on the same data (docs/procedures.md). */
    REAL("catalyst_kJ_per_L", catalyst_J_per_m3, 1e6, 0, 2000, 57.5, "kJ/L",
         "extra fuel for catalyst light-off after a start from 20 C, per litre displacement"),
    REAL("catalyst_time_s", catalyst_time_s, 1, 1, 600, 30, "s",
         "the light-off fuel is spent over this time after the start"),
    REAL("catalyst_lightoff_K", catalyst_lightoff_K, 1, 373.15, 1073.15, 523.15, "K",
         "catalyst light-off temperature (no extra fuel above it)"),
    REAL("catalyst_hot_K", catalyst_hot_K, 1, 373.15, 1273.15, 773.15, "K",
         "catalyst temperature once lit"),
    REAL("catalyst_tau_h", catalyst_tau_s, 3600, 0.01, 48, 0.4, "h",
         "catalyst cooling time constant, key off"),
    /* Power-split and parallel hybrids keep the engine running after a cold
       start until the coolant is warm (heater and catalyst; the Prius must
       run to 40 C and stops at standstill above 55 C even with the heater on:
       owners' diagnostics, PriusChat "Gen3 warming up stages"); 45 C chosen
       with the catalyst heating below on half of the HEV/PHEV bag data and
       checked on the other half (docs/procedures.md, scripts/cold_start_halves.py). */
    REAL("hybrid_warmup_K", hybrid_warmup_K, 1, 233.15, 393.15, 318.15, "K",
         "hybrids: the engine stays on (at least idling) below this coolant temperature"),
    /* Catalyst heating after a hybrid's cold start (a vehicle with a battery
       and an engine): the engine runs at a raised idle with the spark
       retarded past top dead centre, its work going to the exhaust, so it
       gives no torque to drive or charge, and the battery drives the car.
       Second-generation and third-generation Prius, observed through the
       on-board diagnostics (ken1784, "Gen3 warming up stages", PriusChat,
       2010, stage S1a: about 50 s after the engine's start when the coolant
       starts below 40 C, ignition after top dead centre, "the engine does not
       have enough power to drive Prius or charge battery"; a Gen3 owner's
       account on PriusChat: 45-55 s at 1300-1400 rpm). The window is the
       catalyst's: x (light-off - T_cat) / (light-off - 20 C) at the key-on
       (longer colder, none for a lit catalyst: bag 3). 0 s: no heating mode
       (the controller runs the engine at any load from the start).
       Searched for a citable measurement (2026-12-21): the mechanism is
       Toyota's (US 2008/0216465: spark retard for catalyst warm-up right
       after the start; US 2017/0292464: a hybrid raises engine load, speed
       and retard gradually while the catalyst warms), but no paper or data
       set with the duration and speed was found (EPA420-R-98-006, ANL's 2010
       Prius Level-1 report and Argonne's D3 data only by their first pages;
       CO2MPAS fits the duration to measured data, no default): 50 s and
       1300 rpm stay the owners' figures, checked only through the held-out
       half of the calibration (docs/procedures.md). Searched again (second
       session): two more owners' readings, B. Wilson's ScanGauge logs (the
       ~45 s to a working catalyst, citing an unnamed Toyota SAE paper; an
       80 s low-power rich interval on a 2003 Prius) bracket the 50 s: kept;
       their 0.60 gal/h during the heating is about twice the fuel booked
       here (no-load fuel at 1300 rpm + cold friction + light-off), a weak
       point not changed (the hold was calibrated with it). */
    REAL("hybrid_catalyst_heating_s", hybrid_cat_heat_s, 1, 0, 300, 50, "s",
         "hybrids: after a start with a catalyst at 20 C the engine runs this long at hybrid_catalyst_heating_rpm with no load (retarded spark), the battery drives (scaled by how far below light-off the catalyst is); 0 = off"),
    /* The engine kept on for cabin heat: below this ambient temperature a
       hybrid heating its cabin holds the engine on (at least idling) while
       the cabin is below its set point and the coolant below 60 C (where the
       heater core gives its full capacity), and starts it again when the
       coolant falls below that: the Chevrolet Volt's "engine running due to
       temperature", below 35 F by default (15 F as the driver's option),
       which heats the coolant loop and then runs on the coolant temperature
       (Home Power, "Ask the experts: Volt in cold weather"; InsideEVs,
       "Where the 2016 Chevrolet Volt falls short", 2016). 233.15 K (-40 C):
       never (the cabin then gets only what the warm-up hold gives). */
    REAL("hybrid_heat_ambient_K", hybrid_heat_ambient_K, 1, 233.15, 323.15, 274.817, "K",
         "hybrids: below this ambient the engine is held on for cabin heat while the cabin is below its set point and the coolant below 60 C"),
    REAL("hybrid_catalyst_heating_rpm", hybrid_cat_heat_radps, HEV_RADPS_PER_RPM, 500, 3000, 1300, "rpm",
         "hybrids: engine speed while heating the catalyst (at least the engine's idle speed)"),
    /* SC03 (40 CFR 86.161: 95 F, 40 % RH, 850 W/m^2 of solar load, A/C on):
       0 = the lumped cabin below (cabin.h); a value > 0 replaces it by a
       constant compressor power at 35 C (scaled linearly from 22 C). */
    REAL("ac_power_kW", ac_power_W, 1e3, 0, 20, 0, "kW",
         "constant A/C compressor power at 35 C with 850 W/m2 solar load (scaled from 22 C); 0 = from the cabin model"),
    /* R-134a systems at 35 C ambient: COP about 2 (Farrington & Rugh,
       NREL/CP-540-28960, 2000). */
    REAL("ac_cop", ac_cop, 1, 0.5, 10, 2.0, "", "A/C cooling capacity over compressor input"),
    /* The cabin of a mid-size car of 1631 kg test mass (midsize-sedan),
       assumed (no measured cabin data here; docs/procedures.md checks the
       result against the compressor power 'hevsim validate' was calibrated
       with): the air (~3 m^3, 3.5 kJ/K) and the seats and trim that follow
       it (~45 kg at ~1.2 kJ/(kg K)). The cabin_* heat capacity, UA and glazing,
       ac_cooling_max and heater_kW are this reference car's and are scaled to
       the vehicle's test mass m (body + pack) by geometric similarity
       (hev_thermal_cabin): lengths ~ (m/m_ref)^(1/3), so heat capacity
       (volume) x m/m_ref, shell conductance, glazing and the A/C's and
       heater's capacities (set by the shell and solar loads) x
       (m/m_ref)^(2/3); the outside air, occupant and set point are not
       scaled (one driver). */
    REAL("cabin_reference_mass_kg", cabin_reference_mass_kg, 1, 0, 1e5, 1631, "kg",
         "test mass of the car the cabin_*, ac_cooling_max and heater values describe (scaled to this vehicle's mass); 0 = use them unscaled"),
    REAL("cabin_heat_capacity_kJ_per_K", cabin_heat_capacity_JpK, 1e3, 1, 1000, 60, "kJ/K",
         "cabin (SC03 and cold FTP): heat capacity of the air and the interior that follows it (reference car)"),
    /* ~12 m^2 of shell (glass ~5.7 W/(m^2 K), insulated panels less) at speed */
    REAL("cabin_ua_W_per_K", cabin_ua_WpK, 1, 1, 1000, 75, "W/K",
         "cabin: shell conductance to ambient (reference car)"),
    /* ~2.8 m^2 of glazing x solar heat gain coefficient ~0.5 */
    REAL("cabin_solar_area_m2", cabin_solar_area_m2, 1, 0, 10, 1.4, "m2",
         "SC03 cabin: glazing area x solar heat gain coefficient (850 W/m2 through it; reference car)"),
    /* outside air at ~120 m^3/h (A/C on recirculation lets some in) */
    REAL("cabin_fresh_air_kgps", cabin_fresh_air_kgps, 1, 0, 1, 0.04, "kg/s",
         "cabin: outside air through the evaporator or heater core (its heat and water are cooled)"),
    /* one driver, seated: ~70 W sensible (ASHRAE Handbook of Fundamentals,
       heat gain from occupants) */
    REAL("cabin_occupant_W", cabin_occupant_W, 1, 0, 2000, 70, "W", "cabin: occupants' sensible heat"),
    REAL("cabin_setpoint_K", cabin_setpoint_K, 1, 283.15, 303.15, 295.15, "K",
         "cabin: the A/C or the heater holds this temperature"),
    /* passenger-car evaporators: 5-7 kW */
    REAL("ac_cooling_max_kW", ac_cooling_max_W, 1e3, 0.1, 30, 6.0, "kW",
         "SC03: evaporator capacity, sensible + latent (reference car)"),
    REAL("ac_coil_K", ac_coil_K, 1, 268.15, 293.15, 278.15, "K",
         "SC03: air leaves the evaporator saturated at this temperature (latent load)"),
    /* Cold FTP at -7 C: the cabin's heat demand while warming up is 3-5 kW
       (Farrington & Rugh, NREL/CP-540-28960, 2000); the heater's capacity
       is taken at the top of that range for the reference car. With an
       engine it comes from the coolant (nothing below 30 C, all of it from
       60 C); without one from the battery through heater_cop. */
    REAL("heater_kW", heater_power_W, 1e3, 0, 20, 5.0, "kW",
         "cold FTP: heater capacity, heat into the cabin (reference car); 0 = no heating"),
    REAL("heater_cop", heater_cop, 1, 0.5, 5, 1.0, "",
         "electric cabin heating (no engine heat): heat over electricity (PTC 1, heat pump 2-3)"),
    /* Supplemental electric air heater (PTC ceramic elements in the HVAC
       module after the heater core) of engine vehicles whose coolant is slow
       to heat the cabin: Volvo's 2008-2012 XC70 service information ("PTC
       element", climate system design and function): fitted to diesels, and
       to four-cylinder petrol engines in some cold markets, "the coolant does
       not emit sufficient heat, especially during the initial minutes after
       the engine has been started"; maximum output 1250 W. Volkswagen's
       auxiliary air heater Z35 (2012 Beetle 2.0 T service information,
       "switch-on criteria"): on with the engine running, coolant below 75 C
       and outside air below 8 C, in two stages limited by the generator's
       load. Default 0: no PTC (most US gasoline cars heat from the coolant
       alone; docs/procedures.md); 1-1.5 kW for a PTC-equipped car. Hybrids
       too (built-in and ratings path): their makers heat from the engine,
       Toyota's owner's manuals (2015 Prius Plug-in, 2013 Highlander Hybrid)
       listing "When the heater is switched on" among the conditions in which
       the engine may not stop (hybrid_heat_ambient_K's hold), Hyundai's 2012
       Sonata Hybrid manual the pack's loads as motor, HSG, inverter/LDC and
       A/C compressor, no heater; no public source gave a US HEV a PTC. The
       heater runs only in the cold FTP's heating (below 15 C) and gives the
       part of the cabin's demand the coolant cannot (its electricity is
       drawn from the alternator of a conventional car, from the pack of a
       hybrid; 1 W of heat per W). */
    REAL("ptc_heater_kW", ptc_heater_W, 1e3, 0, 10, 0, "kW",
         "engine vehicles, cold FTP: supplemental electric (PTC) cabin heater, heat = electricity (alternator or pack); gives what the coolant cannot; 0 = none"),
    REAL("ptc_coolant_max_K", ptc_coolant_max_K, 1, 283.15, 393.15, 348.15, "K",
         "engine vehicles: the PTC heater is off at and above this coolant temperature (VW Z35: 75 C)"),
    REAL("blower_kW", blower_power_W, 1e3, 0, 2, 0.2, "kW", "cabin fan, electric, with climate on"),
    /* Cold transmission: the EU JRC's CO2MPAS gearbox model (co2mpas/
       defaults.py, get_gear_box_efficiency_constants, cold against hot;
       component_data.md section 3), the input torque interpolated between
       its cold constants at 40 C and its hot ones at 80 C (thermal.h). The
       defaults are the automatic's differences: spin gbp00 0.6959 - 0.2982
       = 0.3976 N m, gbp10 5.1716e-4 - 1.5479e-4 N m/rpm, torque efficiency
       0.96922 / 0.97937; a manual's or DCT's (ratings path) 7.799e-5 N m/rpm
       and 0.97937 / 0.98952. Off by default: the built-in vehicles' gearbox
       losses are not CO2MPAS's hot ones. */
    {.key = "gearbox_model", .type = HEV_P_BOOL, .offset = OFF(gearbox_model), .scale = 1, .def = 0,
     .unit = "", .help = "cold transmission in the test procedures (stepped gearboxes): the oil warms from the start temperature, CO2MPAS's cold losses below 80 C"},
    /* CO2MPAS (calculate_equivalent_gear_box_heat_capacity): oil's 2090
       J/(kg K) x 0.25 of the engine's heated mass, 0.57 of its mass (0.4208
       kg/kW x rated power + 60 kg; x 1.1 for a diesel). */
    REAL("gearbox_heat_capacity_kJ_per_K", gearbox_heat_capacity_JpK, 1e3, 0, 1e3, 0, "kJ/K",
         "transmission heat capacity (gearbox_model); 0 = 2090 J/(kg K) x 0.25 x 0.57 x (0.4208 kg/kW x rated power + 60 kg), x 1.1 for a diesel (CO2MPAS)"),
    REAL("gearbox_cold_spin_Nm", gearbox_cold_spin_Nm, 1, 0, 100, 0.397648188, "N*m",
         "gearbox_model: spin loss at the gearbox input added when cold (CO2MPAS automatic: 0.3976)"),
    REAL("gearbox_cold_spin_Nm_per_krpm", gearbox_cold_spin_Nm_per_radps, 1e-3 / HEV_RADPS_PER_RPM, 0,
         100, 0.3623698, "N*m/krpm",
         "gearbox_model: spin loss per 1000 rpm of input speed added when cold (CO2MPAS automatic: 0.3624, manual 0.0780)"),
    /* Oil-to-coolant heat exchanger: Toyota's "ATF warmer" takes coolant
       straight from the engine "to warm up the ATF quickly even before the
       engine thermostat opens" (Toyota repair manual, ATF warmer
       construction), Nissan's "A/T fluid warmer" on the front of the block
       (2013 Infiniti QX56 service manual). A bound on UA: the ATF side's
       capacity rate at GM's minimum cooler flow at 49 C, 1.7 gal/min
       (2003 Cadillac CTS service manual, aluminium cooler) = 0.107 L/s x
       0.86 kg/L x 2090 J/(kg K) = 193 W/K (effectiveness 1). Off by default
       and in the ratings path: with it the FTP75 rows of hevsim validate are
       worse (docs/validation.md, cold transmission). */
    REAL("gearbox_warmer_W_per_K", gearbox_warmer_WpK, 1, 0, 1e4, 0, "W/K",
         "gearbox_model: oil-to-coolant heat exchanger (ATF warmer), heat = this x (coolant - oil) with the engine turning; 0 = none"),
    REAL("gearbox_cold_efficiency", gearbox_cold_efficiency, 1, 0.5, 1, 0.96921995 / 0.97936885, "",
         "gearbox_model: torque efficiency cold over hot (CO2MPAS automatic 0.96922 / 0.97937, manual 0.97937 / 0.98952)"),
};

const hev_schema hev_thermal_schema = {"thermal", params, (int)(sizeof params / sizeof *params)};

double hev_thermal_cabin_scale(const hev_thermal_params *p, double mass_kg) {
  return p->cabin_reference_mass_kg > 0 && mass_kg > 0 ? mass_kg / p->cabin_reference_mass_kg : 1.0;
}

void hev_thermal_cabin(const hev_thermal_params *p, double mass_kg, hev_cabin_params *c) {
  double s = hev_thermal_cabin_scale(p, mass_kg), s23 = cbrt(s * s);
  c->heat_capacity_JpK = p->cabin_heat_capacity_JpK * s;
  c->ua_WpK = p->cabin_ua_WpK * s23;
  c->solar_area_m2 = p->cabin_solar_area_m2 * s23;
  c->fresh_air_kgps = p->cabin_fresh_air_kgps;
  c->occupant_W = p->cabin_occupant_W;
  c->setpoint_K = p->cabin_setpoint_K;
  c->cooling_max_W = p->ac_cooling_max_W * s23;
  c->cop = p->ac_cop;
  c->coil_K = p->ac_coil_K;
}

double hev_thermal_heater_W(const hev_thermal_params *p, double mass_kg) {
  double s = hev_thermal_cabin_scale(p, mass_kg);
  return p->heater_power_W * cbrt(s * s);
}

double hev_thermal_ptc_share_W(double q_W, double coolant_W) {
  double c = coolant_W > 0 ? coolant_W : 0.0, ptc = q_W - c;
  return ptc > 0 ? ptc : 0.0;
}

double hev_thermal_ptc_avail_W(const hev_thermal_params *p, double coolant_K) {
  return coolant_K < p->ptc_coolant_max_K ? p->ptc_heater_W : 0.0;
}

double hev_thermal_heater_share(const hev_thermal_state *s) {
  double share = (s->engine_K - 303.15) / (HEV_THERMAL_HEATER_FULL_K - 303.15);
  return share < 0 ? 0 : share > 1 ? 1 : share;
}

void hev_thermal_params_default(hev_thermal_params *p) {
  memset(p, 0, sizeof *p);
  hev_schema_defaults(&hev_thermal_schema, p);
}

int hev_thermal_params_check(const hev_thermal_params *p, hev_err *e) {
  if (!(p->catalyst_hot_K > p->catalyst_lightoff_K))
    return hev_error_set(e, HEV_EINVAL,
                         "thermal.catalyst_hot_K: expected above catalyst_lightoff_K (%g K), got %g K",
                         p->catalyst_lightoff_K, p->catalyst_hot_K);
  if (!(p->thermostat_K > T20_K))
    return hev_error_set(e, HEV_EINVAL, "thermal.thermostat_K: expected above 293.15 K, got %g K",
                         p->thermostat_K);
  return HEV_OK;
}

void hev_thermal_init(hev_thermal *m, const hev_thermal_params *p, const hev_engine *engine) {
  m->p = *p;
  m->engine = engine;
  m->displacement_m3 = engine ? hev_engine_params_of(engine)->displacement_m3 : 0.0;
  /* no displacement (friction table, zero friction): 57.5 kW per litre, a 2.0 L at 115 kW */
  if (engine && !(m->displacement_m3 > 0))
    m->displacement_m3 = hev_engine_params_of(engine)->power_W / 57.5e3 * 1e-3;
  if (!(m->p.heat_capacity_JpK > 0))
    m->p.heat_capacity_JpK = m->p.heat_capacity_per_L_JpK * m->displacement_m3;
  if (!(m->p.heat_capacity_JpK > 0)) m->p.heat_capacity_JpK = 1.0; /* no engine: inert */
  if (!(m->p.gearbox_heat_capacity_JpK > 0) && engine) {
    const hev_engine_params *ep = hev_engine_params_of(engine);
    double mass_kg = (0.4208e-3 * ep->power_W + 60.0) * (ep->fuel == HEV_FUEL_DIESEL ? 1.1 : 1.0);
    m->p.gearbox_heat_capacity_JpK = 2090.0 * 0.25 * 0.57 * mass_kg;
  }
  if (!(m->p.gearbox_heat_capacity_JpK > 0)) m->p.gearbox_heat_capacity_JpK = 1.0;
}

static double catalyst_fuel_J(const hev_thermal *m, double cat_K) {
  const hev_thermal_params *p = &m->p;
  if (cat_K >= p->catalyst_lightoff_K || !m->engine) return 0.0;
  return p->catalyst_J_per_m3 * m->displacement_m3 * (p->catalyst_lightoff_K - cat_K) /
         (p->catalyst_lightoff_K - T20_K);
}

double hev_thermal_catalyst_heating_s(const hev_thermal *m, const hev_thermal_state *s) {
  const hev_thermal_params *p = &m->p;
  if (!p->engine_model || !m->engine || !(s->catalyst_K < p->catalyst_lightoff_K)) return 0.0;
  return p->hybrid_cat_heat_s * (p->catalyst_lightoff_K - s->catalyst_K) / (p->catalyst_lightoff_K - T20_K);
}

void hev_thermal_cold(const hev_thermal *m, double ambient_K, hev_thermal_state *s) {
  memset(s, 0, sizeof *s);
  s->ambient_K = ambient_K;
  s->engine_K = s->catalyst_K = s->gearbox_K = ambient_K;
  hev_thermal_key_on(m, s);
}

void hev_thermal_hot(const hev_thermal *m, double ambient_K, hev_thermal_state *s) {
  memset(s, 0, sizeof *s);
  s->ambient_K = ambient_K;
  s->engine_K = m->p.thermostat_K;
  s->catalyst_K = m->p.catalyst_hot_K;
  s->gearbox_K = m->p.thermostat_K - 5.0;
}

void hev_thermal_key_on(const hev_thermal *m, hev_thermal_state *s) {
  s->since_start_s = 0.0;
  s->catalyst_left_J = m->p.engine_model ? catalyst_fuel_J(m, s->catalyst_K) : 0.0;
}

void hev_thermal_soak(const hev_thermal *m, hev_thermal_state *s, double t_s) {
  double a = s->ambient_K;
  s->engine_K = a + (s->engine_K - a) * exp(-t_s / m->p.soak_tau_s);
  s->catalyst_K = a + (s->catalyst_K - a) * exp(-t_s / m->p.catalyst_tau_s);
  s->gearbox_K = a + (s->gearbox_K - a) * exp(-t_s / m->p.soak_tau_s);
}

double hev_thermal_friction_ratio(const hev_thermal *m, double T_K) {
  double th = m->p.thermostat_K;
  if (T_K >= th) return 1.0;
  double k = log(m->p.friction_ratio_20C) / (th - T20_K);
  return exp(k * (th - T_K));
}

/* The friction that the cold oil multiplies: Heywood's Barnes-Moss total
 * FMEP (eq. 13.20) x displacement / (4 pi), whatever the engine's own hot
 * friction. The extra friction of a cold engine is the oil film's viscous
 * shear in bearings, ring pack and valve train, set by the engine's size
 * (displacement) and the oil's viscosity ratio; the hot friction table is
 * not its measure: the ratings path's 0.65 x Barnes-Moss was fitted together
 * with the SI map's throttling and load terms to a hot map (EPA ALPHA Mazda
 * 2.0, docs/validation.md), and multiplying it cut the cold increment of
 * every ratings-path car to 0.65 of the one friction_ratio_20C was calibrated
 * with (cold-start penalty 1.6 % against 3.0 % measured, conventional cars;
 * docs/procedures.md). */
static double cold_reference_Nm(const hev_thermal *m, double w) {
  return hev_engine_fmep_barnes_moss_Pa(w) * m->displacement_m3 / (4 * HEV_PI);
}

/* Extra fuel power for `dT_Nm` more indicated torque at (w, T): the map's
 * marginal fuel per torque, over a step of dT below full load. */
static double extra_fuel_W(const hev_engine *g, double w, double T, double dT) {
  double tmax = hev_engine_torque_max_Nm(g, w);
  double hi = T + dT < tmax ? T + dT : tmax, lo = hi - dT;
  hev_engine_op a, b;
  hev_engine_eval(g, w, lo, &a);
  hev_engine_eval(g, w, hi, &b);
  double slope = (b.fuel_W - a.fuel_W) / dT; /* W of fuel per N m */
  if (!(slope > w)) slope = w / 0.35;        /* flat or clipped map: Willans e = 0.35 */
  return slope * dT;
}

void hev_thermal_advance(const hev_thermal *m, hev_thermal_state *s, double dt_s, int engine_on,
                         double omega_radps, double torque_Nm, double fuel_W,
                         double cabin_heat_W, hev_thermal_step *out) {
  memset(out, 0, sizeof *out);
  s->since_start_s += dt_s;
  if (!m->p.engine_model || !m->engine) return;
  const hev_thermal_params *p = &m->p;
  double extra_W = 0.0, loss_W = 0.0;
  if (engine_on && omega_radps > 0) {
    if (fuel_W > 0) {
      double r = hev_thermal_friction_ratio(m, s->engine_K);
      double dT = (r - 1.0) * cold_reference_Nm(m, omega_radps);
      if (dT > 0) extra_W = extra_fuel_W(m->engine, omega_radps, torque_Nm, dT);
    }
    loss_W = fuel_W + extra_W - omega_radps * torque_Nm;
    if (loss_W < 0) loss_W = 0;
  }
  out->friction_fuel_J = extra_W * dt_s;
  if (s->catalyst_left_J > 0) {
    double rate = p->catalyst_J_per_m3 * m->displacement_m3 / p->catalyst_time_s;
    double use = rate * dt_s < s->catalyst_left_J ? rate * dt_s : s->catalyst_left_J;
    out->catalyst_fuel_J = use;
    s->catalyst_left_J -= use;
    if (s->catalyst_left_J <= 0) s->catalyst_K = p->catalyst_hot_K;
  }
  double C = p->heat_capacity_JpK, hA = C / p->soak_tau_s;
  out->heat_in_J = p->heat_fraction * loss_W * dt_s;
  out->heat_out_J = (hA * (s->engine_K - s->ambient_K) + cabin_heat_W) * dt_s;
  double T = s->engine_K + (out->heat_in_J - out->heat_out_J) / C;
  if (T > p->thermostat_K) { /* the radiator takes the rest */
    out->heat_out_J += (T - p->thermostat_K) * C;
    T = p->thermostat_K;
  }
  s->engine_K = T;
}

double hev_thermal_gearbox_cold_share(double T_K) {
  double x = (HEV_THERMAL_GEARBOX_HOT_K - T_K) / (HEV_THERMAL_GEARBOX_HOT_K - HEV_THERMAL_GEARBOX_COLD_K);
  return x < 0 ? 0.0 : x > 1 ? 1.0 : x;
}

/* The oil-to-coolant heat exchanger (ATF warmer) over dt_s with the engine
 * turning (its water pump and the gearbox's oil pump running): the oil at
 * T_K tends to the coolant's coolant_K with the time constant C / UA
 * (exact for a constant coolant temperature over the step; the caller takes
 * the heat from the coolant). */
static double warmer_K(const hev_thermal_params *p, double T_K, double coolant_K, double dt_s) {
  if (!(p->gearbox_warmer_WpK > 0)) return T_K;
  return coolant_K + (T_K - coolant_K) * exp(-p->gearbox_warmer_WpK * dt_s / p->gearbox_heat_capacity_JpK);
}

double hev_thermal_gearbox_extra_W(const hev_thermal *m, const hev_thermal_state *s,
                                   double w_in_radps, double p_in_W, double eta_hot) {
  const hev_thermal_params *p = &m->p;
  double x = hev_thermal_gearbox_cold_share(s->gearbox_K);
  if (!p->gearbox_model || !(x > 0 && p_in_W > 0 && w_in_radps > 0 && eta_hot > 0)) return 0.0;
  double f = p->gearbox_cold_efficiency;
  double spin_Nm = p->gearbox_cold_spin_Nm + p->gearbox_cold_spin_Nm_per_radps * w_in_radps;
  return x * (p_in_W * (1.0 / f - 1.0) + w_in_radps * spin_Nm / (f * eta_hot));
}

double hev_thermal_gearbox_advance(const hev_thermal *m, hev_thermal_state *s, double dt_s,
                                   double w_in_radps, double p_in_W, double loss_W,
                                   double eta_hot, double omega_radps, double torque_Nm,
                                   double fuel_W) {
  const hev_thermal_params *p = &m->p;
  if (!p->engine_model || !p->gearbox_model || !m->engine || !(dt_s > 0)) return 0.0;
  double extra_W = 0.0, fuel_J = 0.0;
  if (fuel_W > 0 && omega_radps > 0) {
    extra_W = hev_thermal_gearbox_extra_W(m, s, w_in_radps, p_in_W, eta_hot);
    if (extra_W > 0)
      fuel_J = extra_fuel_W(m->engine, omega_radps, torque_Nm, extra_W / omega_radps) * dt_s;
  }
  double heat_J = ((loss_W > 0 ? loss_W : 0.0) + extra_W) * dt_s;
  double T = s->gearbox_K + heat_J / p->gearbox_heat_capacity_JpK, top = p->thermostat_K - 5.0;
  if (omega_radps > 0) { /* the heat the oil takes (or gives) leaves (or warms) the coolant */
    double Tw = warmer_K(p, T, s->engine_K, dt_s);
    s->engine_K -= (Tw - T) * p->gearbox_heat_capacity_JpK / p->heat_capacity_JpK;
    T = Tw;
  }
  if (T > top) T = s->gearbox_K > top ? s->gearbox_K : top;
  s->gearbox_K = T;
  return fuel_J;
}

void hev_thermal_idle(const hev_thermal *m, hev_thermal_state *s, double dt_s, double cabin_heat_W,
                      double *idle_J, hev_thermal_step *out) {
  double w = m->engine ? hev_engine_params_of(m->engine)->speed_idle_radps : 0.0;
  hev_thermal_idle_at(m, s, dt_s, w, cabin_heat_W, idle_J, out);
}

void hev_thermal_idle_at(const hev_thermal *m, hev_thermal_state *s, double dt_s, double w,
                         double cabin_heat_W, double *idle_J, hev_thermal_step *out) {
  *idle_J = 0.0;
  if (!m->p.engine_model || !m->engine) {
    hev_thermal_advance(m, s, dt_s, 0, 0, 0, 0, cabin_heat_W, out);
    return;
  }
  hev_engine_op op;
  hev_engine_eval(m->engine, w, 0.0, &op);
  *idle_J = op.fuel_W * dt_s;
  hev_thermal_advance(m, s, dt_s, 1, w, 0.0, op.fuel_W, cabin_heat_W, out);
}
