/* Shared by the procedure files: the state carried from phase to phase. */
#ifndef HEVSIM_PROCEDURE_INTERNAL_H
#define HEVSIM_PROCEDURE_INTERNAL_H

#include "hevsim/procedure.h"
#include "hevsim/thermal.h"

typedef struct proc_ctx {
  hev_vehicle_params v;  /* the vehicle (aux and battery temperatures set per segment) */
  hev_engine *engine;    /* for the thermal model's friction and marginal fuel */
  hev_thermal model;
  hev_thermal_state th;
  double ambient_K;
  double soc, soc_min, soc_max;
  double soc_test;       /* NAN, or the SOC the measured run starts at after a prep (balance runs) */
  int has_battery, has_engine, battery_thermal;
  int gearbox_cold;      /* thermal.gearbox_model on a stepped gearbox (conventional or parallel) */
  double gb_on_J[2];     /* this phase's cold-gearbox extra with the engine driving: input work, fuel */
  double gb_off_J;       /* the same input work with the engine off (a hybrid's pack gives it) */
  double battery_K;
  double lhv_Jpkg, density_kgpL;
  double aux_extra_W;    /* climate load on the accessory bus (electric equivalent) */
  double climate_W;      /* the same at its source, for the climate_J bin */
  double cabin_heat_W;   /* heat drawn from the coolant for the cabin (this step) */
  int heating;           /* cold FTP: the cabin is heated toward its set point */
  hev_cabin_params cab;  /* the cabin, scaled to the vehicle */
  hev_cabin_env cab_env; /* ambient, no sun */
  double cabin_K;        /* heating: the cabin air's temperature */
  double heater_max_W;   /* heating: the heater's capacity */
  double heat_J, heat_s; /* heating: heat into the cabin and driven time, for the mean */
  double heat_elec_W;    /* heating without an engine: the heater's electric power this run */
  double ptc_elec_W;     /* heating with an engine: the PTC's mean electric power booked this run */
  double ptc_run_J;      /* the PTC's heat (= electricity) given to the cabin this run, step by step */
  int ptc_passes;        /* runs of the last segment until the booked mean matched (at most PTC_PASSES_MAX) */
  int ptc_passes_max;    /* the most any segment needed */
  double ptc_mismatch_W; /* largest |booked - given| mean of a segment's last pass */
  double sc03_duration_s; /* SC03: the A/C run's length, for the cabin model */
  int ac_cabin_model;     /* the A/C load came from the cabin model */
  hev_cabin_run cabin;    /* its result */
  double stop_miss_mps;  /* > 0: a segment ends where the speed falls this far below the trace */
  int stopped;           /* the last segment ended so (its last phase is partial) */
  int nphases_done;      /* phases the last segment closed */
  int max_cycles;        /* range tests */
  double charger_eff;
  hev_proc_trace *trace; /* NULL: none recorded */
  double t_test_s;       /* the test's clock at the current segment's start */
  int trace_failed;      /* out of memory while recording */
  double cat_heat_left_s; /* hybrids: catalyst heating still to run after this key-on */
  hev_control_hook cat_hook; /* holds the engine off (no load) while it heats the catalyst */
  hev_control_hook ss_hook;  /* conventional stop-start: keeps the engine on at a stop (cold, A/C) */
  /* Charge-depleting tests (cd-udds, cd-hwfet): a plug-in's engine starts
     only when the controller needs it, so the hybrids' key-on cold-start
     stages (catalyst heating, warm-up hold) wait for its first start
     (cd_wait_engine); the distance driven before it (all-electric range) */
  int cd_wait_engine, engine_started;
  double driven_m, engine_start_m; /* engine_start_m NAN until the first start */
  int hfet_after;        /* hwfet: HEV_HFET_AFTER_FTP or _UDDS (hev_proc_options) */
} proc_ctx;

int proc_ctx_init(proc_ctx *c, const hev_vehicle_params *v, double ambient_K, int thermal,
                  hev_err *e);
void proc_ctx_free(proc_ctx *c);

/* One run over `cy`, cut into `nph` phases ending at t_split[i] (the last
 * one at or before the cycle's end); phase i is named names[i]. The SOC and
 * the temperatures carry on in c. */
int proc_segment(proc_ctx *c, const hev_cycle *cy, int nph, const double *t_split,
                 const char *const *names, hev_phase *out, hev_err *e);

/* Phase b appended to acc (additive totals, thermal bins, end state). */
void proc_phase_add(proc_ctx *c, hev_phase *acc, const hev_phase *b);

/* SAE J1634 multi-cycle range test (procedure_mct.c). */
int proc_mct(proc_ctx *c, hev_proc_result *r, hev_err *e);
/* The share of the battery's SOC window (soc_max to soc_min) used by a range
 * test from soc_max that ends at soc_final (NAN without a window). */
double proc_window_used(const proc_ctx *c, double soc_final);

/* One run of the whole procedure from initial SOC soc0 (NAN: the vehicle's),
 * with its totals and headline figures (procedure.c). soc_test (NAN: as the
 * prep leaves it) sets the SOC at the start of a prepped procedure's
 * measured run (HWFET, US06, SC03), as a laboratory adjusts the pack for
 * SAE J1711 Appendix C's tests at different starting charge. */
int proc_attempt(const hev_vehicle_params *v, int proc, const hev_proc_options *o, double soc0,
                 double soc_test, hev_proc_result *r, hev_err *e);
/* The procedure has a prep run before its measured run. */
int proc_has_prep(int proc);
/* The headline figures from the phases (with r->nec_S's correction). */
void proc_headline(hev_proc_result *r);
/* SAE J1711 charge balance of a vehicle with a battery and an engine
 * (procedure_balance.c). */
int proc_balanced(const hev_vehicle_params *v, int proc, const hev_proc_options *o,
                  hev_proc_result *r, hev_err *e);

/* Key off for t_s: the engine, catalyst and battery cool towards ambient. */
void proc_soak(proc_ctx *c, double t_s);

#endif
