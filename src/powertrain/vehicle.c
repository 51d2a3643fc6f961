/* Vehicle parameters: the sections of a vehicle file, built-ins, --set. */
#include "hevsim/vehicle.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/embedded.h"
#include "powertrain/bus_link.h"
#include "powertrain/parallel_clutch.h"
#include "powertrain/plug_in.h"
#include "hevsim/paramfile.h"
#include "hevsim/units.h"

static const char *const arch_names[] = {"conventional", "bev", "series", "parallel",
                                         "powersplit", "fuelcell", NULL};

const char *hev_arch_name(int arch) {
  return arch >= 0 && arch < HEV_ARCH_N ? arch_names[arch] : "?";
}

static const hev_param info_params[] = {
    {.key = "name", .type = HEV_P_STRING, .offset = offsetof(hev_vehicle_info, name), .unit = "",
     .help = "vehicle name", .flags = HEV_PF_REQUIRED},
    {.key = "architecture", .type = HEV_P_ENUM, .offset = offsetof(hev_vehicle_info, architecture),
     .unit = "", .help = "powertrain architecture", .names = arch_names, .flags = HEV_PF_REQUIRED},
    {.key = "description", .type = HEV_P_STRING, .offset = offsetof(hev_vehicle_info, description),
     .unit = "", .help = "one line: what the vehicle is and where its data come from",
     .max_count = HEV_TEXT_MAX},
};
static const hev_schema info_schema = {"", info_params, 3};

static const hev_param aux_params[] = {
    /* 300 W: a typical electrical accessory load with no air conditioning
       (FASTSim's default vehicle files use 0.3-0.7 kW). */
    {.key = "power_kW", .type = HEV_P_REAL, .offset = offsetof(hev_aux_params, power_W),
     .scale = 1e3, .min = 0, .max = 100, .def = 0.3, .unit = "kW",
     .help = "electrical accessory load"},
    /* Claw-pole alternators run at 50-65 % (Bosch Automotive Handbook). */
    {.key = "alternator_efficiency", .type = HEV_P_REAL,
     .offset = offsetof(hev_aux_params, alternator_efficiency), .scale = 1, .min = 0.05, .max = 1,
     .def = 0.6, .unit = "", .help = "alternator efficiency (conventional vehicles)"},
};
static const hev_schema aux_schema = {"aux", aux_params, 2};

static const hev_param control_params[] = {
    {.key = "regen_fraction", .type = HEV_P_REAL,
     .offset = offsetof(hev_control_params, regen_fraction), .scale = 1, .min = 0, .max = 1,
     .def = 1, .unit = "", .help = "largest share of braking the electric machine may take"},
    {.key = "regen_speed_min_kmh", .type = HEV_P_REAL,
     .offset = offsetof(hev_control_params, regen_speed_min_mps), .scale = HEV_MPS_PER_KMH,
     .min = 0, .max = 50, .def = 5, .unit = "km/h",
     .help = "regeneration fades linearly to zero below this speed"},
    {.key = "stop_start", .type = HEV_P_BOOL, .offset = offsetof(hev_control_params, stop_start),
     .def = 0, .unit = "", .help = "engine off at rest (conventional); the test procedures keep it "
     "running at a stop until warm (coolant at the thermostat) and with the cabin climate on"},
};
static const hev_schema control_schema = {"control", control_params, 3};

static const hev_section sections[HEV_SEC_N] = {
    [HEV_SEC_VEHICLE] = {"", offsetof(hev_vehicle_params, info), &info_schema},
    [HEV_SEC_BODY] = {"body", offsetof(hev_vehicle_params, body), &hev_body_schema},
    [HEV_SEC_AUX] = {"aux", offsetof(hev_vehicle_params, aux), &aux_schema},
    [HEV_SEC_CONTROL] = {"control", offsetof(hev_vehicle_params, control), &control_schema},
    [HEV_SEC_BATTERY] = {"battery", offsetof(hev_vehicle_params, battery), &hev_battery_schema},
    [HEV_SEC_MOTOR] = {"motor", offsetof(hev_vehicle_params, motor), &hev_motor_schema},
    [HEV_SEC_ENGINE] = {"engine", offsetof(hev_vehicle_params, engine), &hev_engine_schema},
    [HEV_SEC_GEARBOX] = {"gearbox", offsetof(hev_vehicle_params, gearbox), &hev_gearbox_schema},
    [HEV_SEC_PARALLEL_CONTROL] = {"parallel_control", offsetof(hev_vehicle_params, parallel_control),
                                  &hev_parallel_control_schema},
    [HEV_SEC_STARTER_GENERATOR] = {"starter_generator",
                                   offsetof(hev_vehicle_params, starter_generator), &hev_motor_schema},
    [HEV_SEC_GENERATOR] = {"generator", offsetof(hev_vehicle_params, generator), &hev_motor_schema},
    [HEV_SEC_PLANETARY] = {"planetary", offsetof(hev_vehicle_params, planetary),
                           &hev_planetary_schema},
    [HEV_SEC_FUELCELL] = {"fuelcell", offsetof(hev_vehicle_params, fuelcell), &hev_fuelcell_schema},
    [HEV_SEC_ULTRACAP] = {"ultracap", offsetof(hev_vehicle_params, ultracap), &hev_ultracap_schema},
    [HEV_SEC_DCDC] = {"dcdc", offsetof(hev_vehicle_params, dcdc), &hev_dcdc_schema},
    [HEV_SEC_SERIES_CONTROL] = {"series_control", offsetof(hev_vehicle_params, series_control),
                                &hev_series_control_schema},
    [HEV_SEC_SPLIT_CONTROL] = {"split_control", offsetof(hev_vehicle_params, split_control),
                               &hev_split_control_schema},
    [HEV_SEC_FC_CONTROL] = {"fc_control", offsetof(hev_vehicle_params, fc_control),
                            &hev_fc_control_schema},
    [HEV_SEC_PMSM] = {"pmsm", offsetof(hev_vehicle_params, pmsm), &hev_pmsm_schema},
    [HEV_SEC_HYBRID_STORE] = {"hybrid_store", offsetof(hev_vehicle_params, hybrid_store),
                              &hev_hybrid_store_schema},
    [HEV_SEC_UC_DCDC] = {"uc_dcdc", offsetof(hev_vehicle_params, uc_dcdc), &hev_dcdc_schema},
    [HEV_SEC_SPEED_COUPLER] = {"speed_coupler", offsetof(hev_vehicle_params, speed_coupler),
                               &hev_speed_coupler_schema},
    [HEV_SEC_THERMAL] = {"thermal", offsetof(hev_vehicle_params, thermal), &hev_thermal_schema},
    [HEV_SEC_CLUTCH] = {"clutch", offsetof(hev_vehicle_params, clutch), &hev_clutch_schema},
    [HEV_SEC_FLYWHEEL] = {"flywheel", offsetof(hev_vehicle_params, flywheel), &hev_flywheel_schema},
    [HEV_SEC_FLYWHEEL_STORE] = {"flywheel_store", offsetof(hev_vehicle_params, flywheel_store),
                                &hev_flywheel_store_schema},
};

const hev_section *hev_vehicle_sections(int *nsec) {
  if (nsec) *nsec = HEV_SEC_N;
  return sections;
}

void hev_vehicle_defaults(hev_vehicle_params *v) {
  memset(v, 0, sizeof *v);
  for (int i = 0; i < HEV_SEC_N; i++)
    hev_schema_defaults(sections[i].schema, (char *)v + sections[i].offset);
}

/* Sections each architecture needs; the others are optional. */
static unsigned needed(int arch) {
  unsigned body = 1u << HEV_SEC_BODY;
  switch (arch) {
  case HEV_ARCH_BEV: return body | 1u << HEV_SEC_BATTERY | 1u << HEV_SEC_MOTOR | 1u << HEV_SEC_GEARBOX;
  case HEV_ARCH_CONVENTIONAL: return body | 1u << HEV_SEC_ENGINE | 1u << HEV_SEC_GEARBOX;
  case HEV_ARCH_PARALLEL:
    return body | 1u << HEV_SEC_BATTERY | 1u << HEV_SEC_MOTOR | 1u << HEV_SEC_ENGINE |
           1u << HEV_SEC_GEARBOX;
  case HEV_ARCH_SERIES:
    return body | 1u << HEV_SEC_BATTERY | 1u << HEV_SEC_MOTOR | 1u << HEV_SEC_ENGINE |
           1u << HEV_SEC_GEARBOX | 1u << HEV_SEC_GENERATOR;
  case HEV_ARCH_POWERSPLIT:
    return body | 1u << HEV_SEC_BATTERY | 1u << HEV_SEC_MOTOR | 1u << HEV_SEC_ENGINE |
           1u << HEV_SEC_GEARBOX | 1u << HEV_SEC_GENERATOR | 1u << HEV_SEC_PLANETARY;
  case HEV_ARCH_FUELCELL:
    return body | 1u << HEV_SEC_BATTERY | 1u << HEV_SEC_MOTOR | 1u << HEV_SEC_GEARBOX |
           1u << HEV_SEC_FUELCELL;
  default: return body;
  }
}

static int check_section(const hev_vehicle_params *v, int sec, hev_err *e) {
  const void *p = (const char *)v + sections[sec].offset;
  switch (sec) {
  case HEV_SEC_BODY: return hev_body_params_check(p, e);
  case HEV_SEC_BATTERY: return hev_battery_params_check(p, e);
  case HEV_SEC_MOTOR: return hev_motor_params_check(p, e);
  case HEV_SEC_ENGINE: return hev_engine_params_check(p, e);
  case HEV_SEC_GEARBOX: return hev_gearbox_params_check(p, e);
  case HEV_SEC_PARALLEL_CONTROL: return hev_parallel_control_params_check(p, e);
  case HEV_SEC_STARTER_GENERATOR: /* its messages say "motor.key" */
    if (hev_motor_params_check(p, e)) return hev_error_prefix(e, "starter_generator: "), HEV_EINVAL;
    return HEV_OK;
  case HEV_SEC_GENERATOR: /* its messages say "motor.key" */
    if (hev_motor_params_check(p, e)) return hev_error_prefix(e, "generator: "), HEV_EINVAL;
    return HEV_OK;
  case HEV_SEC_PLANETARY: return hev_planetary_params_check(p, e);
  case HEV_SEC_FUELCELL: { /* the check prepares its table: on a copy */
    hev_fuelcell_params fc = v->fuelcell;
    return hev_fuelcell_params_check(&fc, e);
  }
  case HEV_SEC_ULTRACAP: return hev_ultracap_params_check(p, e);
  case HEV_SEC_DCDC: {
    hev_dcdc_params dc = v->dcdc;
    return hev_dcdc_params_check(&dc, e);
  }
  case HEV_SEC_SERIES_CONTROL: return hev_series_control_params_check(p, e);
  case HEV_SEC_SPLIT_CONTROL: return hev_split_control_params_check(p, e);
  case HEV_SEC_FC_CONTROL: return hev_fc_control_params_check(p, e);
  case HEV_SEC_PMSM: return hev_pmsm_params_check(p, e);
  case HEV_SEC_HYBRID_STORE: return hev_hybrid_store_params_check(p, e);
  case HEV_SEC_UC_DCDC: { /* its messages say "dcdc.key" */
    hev_dcdc_params dc = v->uc_dcdc;
    if (hev_dcdc_params_check(&dc, e)) return hev_error_prefix(e, "uc_dcdc: "), HEV_EINVAL;
    return HEV_OK;
  }
  case HEV_SEC_SPEED_COUPLER: return hev_speed_coupler_params_check(p, e);
  case HEV_SEC_THERMAL: return hev_thermal_params_check(p, e);
  case HEV_SEC_CLUTCH: return hev_clutch_params_check(p, e);
  case HEV_SEC_FLYWHEEL: return hev_flywheel_params_check(p, e);
  case HEV_SEC_FLYWHEEL_STORE: return hev_flywheel_store_params_check(p, e);
  default: return HEV_OK;
  }
}

/* The architectures whose powertrain simulates a section (0: any). A section
 * a file gives for another architecture would be silently ignored: refused. */
static unsigned simulated_by(int sec) {
  unsigned fc = 1u << HEV_ARCH_FUELCELL, par = 1u << HEV_ARCH_PARALLEL;
  switch (sec) {
  case HEV_SEC_DCDC: /* every architecture with an electric bus (bus_link.h, fuelcell_pt.c) */
    return fc | 1u << HEV_ARCH_BEV | 1u << HEV_ARCH_SERIES | par | 1u << HEV_ARCH_POWERSPLIT;
  case HEV_SEC_ULTRACAP: case HEV_SEC_HYBRID_STORE: case HEV_SEC_UC_DCDC:
    return fc | 1u << HEV_ARCH_BEV; /* fuelcell_pt.c; bev.c through bus_link.h */
  case HEV_SEC_FUELCELL: case HEV_SEC_FC_CONTROL: return fc;
  case HEV_SEC_PARALLEL_CONTROL: case HEV_SEC_STARTER_GENERATOR: case HEV_SEC_SPEED_COUPLER:
  case HEV_SEC_CLUTCH:
    return par;
  case HEV_SEC_PLANETARY: case HEV_SEC_SPLIT_CONTROL: return 1u << HEV_ARCH_POWERSPLIT;
  case HEV_SEC_SERIES_CONTROL: return 1u << HEV_ARCH_SERIES;
  case HEV_SEC_GENERATOR: return 1u << HEV_ARCH_SERIES | 1u << HEV_ARCH_POWERSPLIT;
  case HEV_SEC_PMSM: return 1u << HEV_ARCH_BEV; /* forward-mode d-q dynamics */
  case HEV_SEC_ENGINE: /* a bev or fuel-cell vehicle has none (an engine key there was refused as
                          engine.power_kW "got nan", naming a key nobody gave) */
    return 1u << HEV_ARCH_CONVENTIONAL | 1u << HEV_ARCH_SERIES | par | 1u << HEV_ARCH_POWERSPLIT;
  case HEV_SEC_FLYWHEEL: case HEV_SEC_FLYWHEEL_STORE: return 1u << HEV_ARCH_BEV; /* bus_link.c */
  default: return 0;
  }
}

static int unused_section(const hev_vehicle_params *v, hev_err *e) {
  int arch = v->info.architecture;
  if (arch < 0 || arch >= HEV_ARCH_N) return HEV_OK; /* no powertrain: its callers say so (HEV_EUNSUP) */
  for (int s = 0; s < HEV_SEC_N; s++) {
    unsigned by = simulated_by(s);
    if (!v->present[s] || !by || (by >> v->info.architecture & 1u)) continue;
    char archs[96] = "";
    for (int a = 0; a < HEV_ARCH_N; a++)
      if (by >> a & 1u) {
        size_t n = strlen(archs);
        snprintf(archs + n, sizeof archs - n, "%s%s", n ? "/" : "", hev_arch_name(a));
      }
    return hev_error_set(e, HEV_EINVAL,
                         "vehicle '%s': section '%s' is not simulated in a %s vehicle (only %s): "
                         "remove it or change the architecture",
                         v->info.name, sections[s].name, hev_arch_name(v->info.architecture), archs);
  }
  return HEV_OK;
}

/* 1 if the traction motor turns with the wheels at one ratio: a bev, series
 * or fuel-cell vehicle with a one-ratio gearbox (not a CVT). */
static int rotor_on_wheels(const hev_vehicle_params *v) {
  int a = v->info.architecture;
  const hev_gearbox_params *g = &v->gearbox;
  return (a == HEV_ARCH_BEV || a == HEV_ARCH_SERIES || a == HEV_ARCH_FUELCELL) &&
         v->present[HEV_SEC_MOTOR] && g->type != HEV_GEARBOX_CVT && g->n_ratios == 1;
}

/* A parallel hybrid's EM2 after the gearbox or on the other axle: it turns
 * with the wheels at its own reduction (parallel_control.motor_ratio). */
static int em2_on_wheels(const hev_vehicle_params *v) {
  int l = v->parallel_control.layout;
  return v->info.architecture == HEV_ARCH_PARALLEL && v->present[HEV_SEC_MOTOR] &&
         (l == HEV_PAR_POST || l == HEV_PAR_AXLE);
}

/* A speed-coupling parallel hybrid (parallel_speed.c: its motor's and
 * engine's inertia from the speeds each step leaves). */
static int speed_coupling(const hev_vehicle_params *v) {
  return v->info.architecture == HEV_ARCH_PARALLEL && v->parallel_control.layout == HEV_PAR_SPEED;
}

static int parallel_machines(const hev_vehicle_params *v) {
  return v->info.architecture == HEV_ARCH_PARALLEL && v->parallel_control.layout != HEV_PAR_SPEED;
}

/* A power split's MG2: on the ring through its reduction, the ring on the
 * wheels through the final drive (powersplit.c). */
static int mg2_on_ring(const hev_vehicle_params *v) {
  return v->info.architecture == HEV_ARCH_POWERSPLIT && v->present[HEV_SEC_MOTOR] &&
         v->gearbox.n_ratios >= 1;
}

double hev_vehicle_rotor_mass_kg(const hev_vehicle_params *v) {
  if (!(v->motor.inertia_kgm2 > 0)) return 0.0;
  double r = v->body.wheel_radius_m, G;
  if (rotor_on_wheels(v)) G = v->gearbox.ratios[0] * v->gearbox.final_drive;
  else if (em2_on_wheels(v)) G = v->parallel_control.motor_ratio;
  else if (mg2_on_ring(v))
    G = v->gearbox.ratios[0] * v->gearbox.final_drive * v->split_control.mg2_ratio;
  else return 0.0;
  return v->motor.inertia_kgm2 * G * G / (r * r);
}

int hev_vehicle_road_init(hev_road *r, const hev_vehicle_params *v, hev_err *e) {
  hev_body_params body;
  hev_vehicle_body(v, &body); /* with the pack's mass when it follows capacity */
  int rc = hev_road_init(r, &body, e);
  if (!rc) r->m_eff_kg += hev_vehicle_rotor_mass_kg(v);
  return rc;
}

/* Machine keys no powertrain reads (issue 15 item 8): refused, not ignored.
 * The rotor inertia is simulated where the machine turns with the wheels at
 * one ratio (hev_vehicle_rotor_mass_kg: a one-ratio bev/series/fuel-cell
 * motor, a parallel post/axle EM2, a power split's MG2), for a parallel
 * hybrid's machines in each gear (parallel.c; a speed coupling's motor in
 * parallel_speed.c) and for the engine-generator
 * sets of series (series.c) and power-split (powersplit.c) hybrids; the
 * continuous rating (a thermal state) for a bev's motor, a
 * parallel hybrid's machines (cvt and speed coupling included), a series
 * hybrid's motor (any gearbox) and generator, a fuel-cell car's motor and a
 * power split's MG1 and MG2 (behind a cvt too: the envelope capped before
 * the ratio choice, hev_motor_set_power_cap). Elsewhere (a motor behind
 * several ratios of a bev, series or fuel-cell car) they are refused. */
static int unused_machine_key(const hev_vehicle_params *v, int sec, const hev_motor_params *m,
                              hev_err *e) {
  if (!v->present[sec]) return HEV_OK;
  const char *name = sections[sec].name;
  int par = (parallel_machines(v) && (sec == HEV_SEC_MOTOR || sec == HEV_SEC_STARTER_GENERATOR)) ||
            (speed_coupling(v) && sec == HEV_SEC_MOTOR);
  int wheel = sec == HEV_SEC_MOTOR && (rotor_on_wheels(v) || mg2_on_ring(v));
  int a = v->info.architecture;
  int set = sec == HEV_SEC_GENERATOR && (a == HEV_ARCH_SERIES || a == HEV_ARCH_POWERSPLIT);
  if (m->inertia_kgm2 > 0 && !wheel && !par && !set)
    return hev_error_set(e, HEV_EINVAL,
                         "vehicle '%s': %s.inertia_kgm2 is simulated only for the motor of a bev, "
                         "series or fuel-cell vehicle with a one-ratio gearbox and a power "
                         "split's MG2 (they turn with the wheels), the motor and "
                         "starter_generator of a parallel hybrid (a speed coupling's motor) "
                         "and the generator of a series or power-split hybrid; here "
                         "give it in "
                         "body.rotating_mass_factor (or pmsm.inertia_kgm2 for the forward d-q "
                         "model), or remove it", v->info.name, name);
  int par_cont = v->info.architecture == HEV_ARCH_PARALLEL &&
                 (sec == HEV_SEC_MOTOR ||
                  (sec == HEV_SEC_STARTER_GENERATOR && !speed_coupling(v)));
  int cont_ok = (sec == HEV_SEC_MOTOR &&
                 (a == HEV_ARCH_BEV || a == HEV_ARCH_SERIES || a == HEV_ARCH_FUELCELL)) ||
                (sec == HEV_SEC_MOTOR && a == HEV_ARCH_POWERSPLIT) || set || par_cont;
  if (m->power_cont_W > 0 && !cont_ok)
    return hev_error_set(e, HEV_EINVAL,
                         "vehicle '%s': %s.power_cont_kW is simulated only for the motor of a bev, "
                         "a series hybrid or a fuel-cell car, the motor and generator of a "
                         "power split or a series hybrid and the motor and starter_generator "
                         "of a parallel hybrid (their thermal state); here the peak envelope "
                         "applies at all times: remove it", v->info.name, name);
  return HEV_OK;
}

/* The pack-mass keys need what they divide (battery.h, vehicle.h). */
static int pack_mass_keys(const hev_vehicle_params *v, hev_err *e) {
  const hev_battery_params *b = &v->battery;
  if (!v->present[HEV_SEC_BATTERY] || !(b->specific_power_Wpkg > 0)) return HEV_OK;
  if (!(b->p_max_discharge_W > 0))
    return hev_error_set(e, HEV_EINVAL, "vehicle '%s': battery.specific_power_W_per_kg needs "
                         "battery.p_max_discharge_kW (> 0), the pack power it divides",
                         v->info.name);
  return HEV_OK;
}

double hev_vehicle_pack_mass_kg(const hev_vehicle_params *v) {
  const hev_battery_params *p = &v->battery;
  if (!v->present[HEV_SEC_BATTERY] || !(p->specific_energy_Jpkg > 0)) return 0.0;
  hev_battery *b;
  if (hev_battery_new(p, &b, NULL)) return 0.0;
  double m = hev_battery_energy_J(b) / p->specific_energy_Jpkg;
  hev_battery_free(b);
  if (p->specific_power_Wpkg > 0 && p->p_max_discharge_W / p->specific_power_Wpkg > m)
    m = p->p_max_discharge_W / p->specific_power_Wpkg;
  return m;
}

void hev_vehicle_body(const hev_vehicle_params *v, hev_body_params *out) {
  *out = v->body;
  out->mass_kg += hev_vehicle_pack_mass_kg(v);
}

static int unused_keys(const hev_vehicle_params *v, hev_err *e) {
  int rc = pack_mass_keys(v, e);
  if (!rc) rc = unused_machine_key(v, HEV_SEC_MOTOR, &v->motor, e);
  if (!rc) rc = unused_machine_key(v, HEV_SEC_GENERATOR, &v->generator, e);
  if (!rc) rc = unused_machine_key(v, HEV_SEC_STARTER_GENERATOR, &v->starter_generator, e);
  return rc;
}

/* A dcdc section between the battery and the machines (bus_link.c): not the
 * fuel cell's stack converter, not beside a BEV's ultracap store. */
static int battery_bus(const hev_vehicle_params *v) {
  hev_arch a = v->info.architecture;
  if (!v->present[HEV_SEC_DCDC] || !v->present[HEV_SEC_BATTERY]) return 0;
  if (a == HEV_ARCH_BEV) return !v->present[HEV_SEC_ULTRACAP];
  return a == HEV_ARCH_SERIES || a == HEV_ARCH_PARALLEL || a == HEV_ARCH_POWERSPLIT;
}

/* A hybrid's catalyst heating runs the engine at thermal.hybrid_catalyst_heating_rpm:
 * within its idle and maximum speeds. */
static int catalyst_heating_speed(const hev_vehicle_params *v, hev_err *e) {
  const hev_thermal_params *t = &v->thermal;
  const hev_engine_params *g = &v->engine;
  if (!v->present[HEV_SEC_ENGINE] || !v->present[HEV_SEC_BATTERY] || !t->engine_model ||
      !(t->hybrid_cat_heat_s > 0))
    return HEV_OK;
  double w = t->hybrid_cat_heat_radps;
  if (w >= g->speed_idle_radps * (1 - 1e-12) && (!(g->speed_max_radps > 0) || w <= g->speed_max_radps))
    return HEV_OK;
  return hev_error_set(e, HEV_EINVAL,
                       "thermal.hybrid_catalyst_heating_rpm: expected between engine.speed_idle_rpm (%g) "
                       "and engine.speed_max_rpm (%g), got %g rpm",
                       g->speed_idle_radps / HEV_RADPS_PER_RPM, g->speed_max_radps / HEV_RADPS_PER_RPM,
                       w / HEV_RADPS_PER_RPM);
}

int hev_vehicle_check(const hev_vehicle_params *v, hev_err *e) {
  if (unused_section(v, e) || unused_keys(v, e) || hev_vehicle_check_unread(v, e)) return HEV_EINVAL;
  unsigned need = needed(v->info.architecture);
  if (v->info.architecture == HEV_ARCH_PARALLEL && v->parallel_control.layout == HEV_PAR_SPEED)
    need |= 1u << HEV_SEC_SPEED_COUPLER;
  if ((v->info.architecture == HEV_ARCH_FUELCELL || v->info.architecture == HEV_ARCH_BEV) &&
      v->present[HEV_SEC_ULTRACAP] && !v->present[HEV_SEC_BATTERY])
    need &= ~(1u << HEV_SEC_BATTERY); /* the ultracap alone: fuelcell_pt.c, bev.c */
  if (v->info.architecture == HEV_ARCH_BEV && v->present[HEV_SEC_FLYWHEEL])
    need &= ~(1u << HEV_SEC_BATTERY); /* the rotor alone (bus_link.c) */
  if (v->present[HEV_SEC_FLYWHEEL_STORE]) need |= 1u << HEV_SEC_FLYWHEEL;
  for (int s = 0; s < HEV_SEC_N; s++) {
    if ((need >> s & 1u) && !v->present[s])
      return hev_error_set(e, HEV_EINVAL, "vehicle '%s': a %s vehicle needs a '%s' section",
                           v->info.name, hev_arch_name(v->info.architecture), sections[s].name);
    if (v->present[s] || (need >> s & 1u)) {
      int rc = check_section(v, s, e);
      if (rc) return hev_error_prefix(e, "vehicle '%s': ", v->info.name);
    }
  }
  if (battery_bus(v) && hev__bus_check(v, e)) return hev_error_prefix(e, "vehicle '%s': ", v->info.name);
  if (catalyst_heating_speed(v, e)) return hev_error_prefix(e, "vehicle '%s': ", v->info.name);
  if (hev__plug_in_check(v, e)) return hev_error_prefix(e, "vehicle '%s': ", v->info.name);
  if (v->present[HEV_SEC_CLUTCH] && v->info.architecture == HEV_ARCH_PARALLEL &&
      hev__par_clutch_check(v, e))
    return hev_error_prefix(e, "vehicle '%s': ", v->info.name);
  return HEV_OK;
}

int hev_vehicle_parse(const char *text, size_t len, const char *origin, hev_vehicle_params *v,
                      hev_err *e) {
  hev_vehicle_defaults(v);
  int rc = hev_paramfile_parse_given(text, len, origin, sections, HEV_SEC_N, v, v->present,
                                     &v->given[0][0], HEV_SEC_KEYS_MAX, e);
  if (rc) return rc;
  rc = hev_vehicle_check(v, e);
  if (rc) hev_error_prefix(e, "%s: ", origin);
  return rc;
}

int hev_vehicle_load_file(const char *path, hev_vehicle_params *v, hev_err *e) {
  char *text;
  size_t len;
  int rc = hev_read_file(path, &text, &len, e);
  if (rc) return rc;
  rc = hev_vehicle_parse(text, len, path, v, e);
  free(text);
  return rc;
}

int hev_vehicle_builtin_count(void) {
  int n = 0;
  while (hev__builtin_vehicles[n].name) n++;
  return n;
}

const char *hev_vehicle_builtin_name(int i) {
  return i >= 0 && i < hev_vehicle_builtin_count() ? hev__builtin_vehicles[i].name : NULL;
}

const char *hev_vehicle_builtin_text(int i) {
  return i >= 0 && i < hev_vehicle_builtin_count() ? hev__builtin_vehicles[i].text : NULL;
}

static int builtin_index(const char *name) {
  for (int i = 0; hev__builtin_vehicles[i].name; i++)
    if (strcmp(hev__builtin_vehicles[i].name, name) == 0) return i;
  return -1;
}

int hev_vehicle_builtin(const char *name, hev_vehicle_params *v, hev_err *e) {
  int i = builtin_index(name);
  if (i < 0) {
    char list[512] = "";
    for (int k = 0; hev__builtin_vehicles[k].name; k++) {
      size_t len = strlen(list);
      snprintf(list + len, sizeof list - len, "%s%s", k ? ", " : "", hev__builtin_vehicles[k].name);
    }
    return hev_error_set(e, HEV_ENOTFOUND, "unknown vehicle '%s': not a built-in (%s) nor a file",
                         name, list);
  }
  char origin[HEV_NAME_MAX + 16];
  snprintf(origin, sizeof origin, "builtin:%s", name);
  const char *t = hev__builtin_vehicles[i].text;
  return hev_vehicle_parse(t, strlen(t), origin, v, e);
}

int hev_vehicle_load(const char *name_or_path, hev_vehicle_params *v, hev_err *e) {
  if (builtin_index(name_or_path) >= 0) return hev_vehicle_builtin(name_or_path, v, e);
  /* a name that is no file lists the built-ins; an existing path is read (lstat: a
     dangling symlink or a symlink loop says so, not "not a built-in") */
  struct stat st;
  if (!strchr(name_or_path, '/') && !strchr(name_or_path, '.') && lstat(name_or_path, &st) != 0)
    return hev_vehicle_builtin(name_or_path, v, e);
  return hev_vehicle_load_file(name_or_path, v, e);
}

/* Which given keys the configuration reads now. */
void hev_vehicle_reads_now(const hev_vehicle_params *v, unsigned char r[HEV_SEC_N][HEV_SEC_KEYS_MAX]) {
  for (int s = 0; s < HEV_SEC_N; s++)
    for (int i = 0; i < sections[s].schema->n && i < HEV_SEC_KEYS_MAX; i++)
      r[s][i] = v->given[s][i] == HEV_GIVEN_FILE && hev_vehicle_reads_key(v, s, &sections[s].schema->params[i], NULL);
}

/* A file's key that a --set made unread (--set gearbox.type=cvt on a file
 * with gearbox.ratios) is a spare key, not an error: the user chose the
 * selector. hev_vehicle_spare_key names it for a warning. */
static void spare_file_keys(hev_vehicle_params *v, unsigned char was[HEV_SEC_N][HEV_SEC_KEYS_MAX]) {
  for (int s = 0; s < HEV_SEC_N; s++)
    for (int i = 0; i < sections[s].schema->n && i < HEV_SEC_KEYS_MAX; i++)
      if (was[s][i] && !hev_vehicle_reads_key(v, s, &sections[s].schema->params[i], NULL))
        v->given[s][i] = HEV_GIVEN_SPARE;
}

int hev_vehicle_spare_key(const hev_vehicle_params *v, char *buf, size_t size) {
  for (int s = 0; s < HEV_SEC_N; s++)
    for (int i = 0; i < sections[s].schema->n && i < HEV_SEC_KEYS_MAX; i++)
      if (v->given[s][i] == HEV_GIVEN_SPARE && !hev_vehicle_reads_key(v, s, &sections[s].schema->params[i], NULL)) {
        snprintf(buf, size, "%s%s%s", sections[s].name, s ? "." : "", sections[s].schema->params[i].key);
        return 1;
      }
  return 0;
}

/* A --set key: its section is present, the key given. */
static void mark_given(hev_vehicle_params *v, const char *key) {
  const char *dot = strchr(key, '.');
  int s = HEV_SEC_VEHICLE;
  const char *k = key;
  if (dot) {
    for (s = 1; s < HEV_SEC_N; s++)
      if (strlen(sections[s].name) == (size_t)(dot - key) &&
          strncmp(key, sections[s].name, (size_t)(dot - key)) == 0)
        break;
    if (s == HEV_SEC_N) return;
    v->present[s] = 1;
    k = dot + 1;
  }
  const hev_param *p = hev_schema_find(sections[s].schema, k);
  long i = p ? p - sections[s].schema->params : -1;
  if (i >= 0 && i < HEV_SEC_KEYS_MAX) v->given[s][i] = HEV_GIVEN_SET;
}

void hev_vehicle_mark_set(hev_vehicle_params *v, const char *key,
                          unsigned char was_read[HEV_SEC_N][HEV_SEC_KEYS_MAX]) {
  mark_given(v, key);
  spare_file_keys(v, was_read);
}

int hev_vehicle_apply(hev_vehicle_params *v, const char *assignment, hev_err *e) {
  const char *eq = strchr(assignment, '=');
  if (!eq || eq == assignment)
    return hev_error_set(e, HEV_EINVAL, "--set '%s': expected key=value", assignment);
  char key[160];
  size_t klen = (size_t)(eq - assignment);
  if (klen >= sizeof key) return hev_error_set(e, HEV_EINVAL, "--set: key too long");
  memcpy(key, assignment, klen);
  key[klen] = '\0';
  unsigned char was_read[HEV_SEC_N][HEV_SEC_KEYS_MAX];
  hev_vehicle_reads_now(v, was_read);
  int rc;
  if (!strchr(key, '.')) {
    const hev_param *p = hev_schema_find(&info_schema, key);
    rc = p ? hev_param_set_text(p, &v->info, eq + 1, e)
           : hev_error_set(e, HEV_ENOTFOUND, "unknown key '%s' (see 'hevsim keys')", key);
  } else {
    rc = hev_sections_set_text(sections, HEV_SEC_N, v, key, eq + 1, e);
  }
  if (rc) return hev_error_prefix(e, "--set %s: ", key);
  hev_vehicle_mark_set(v, key, was_read);
  return HEV_OK;
}

/* The writer prints only the keys this configuration reads (so the output
 * loads back: an unread key would be refused). */
static int keep_read(const void *ctx, int sec, const hev_param *p) {
  return hev_vehicle_reads_key(ctx, sec, p, NULL);
}

int hev_vehicle_write_yaml(FILE *f, const hev_vehicle_params *v) {
  return hev_paramfile_write_if(f, sections, HEV_SEC_N, v, v->present, keep_read, v);
}
