/* hevsim vehicles new ARCH: a complete vehicle file derived from spec-sheet
 * ratings by the documented rules, each derived value with its rule; on the
 * public API alone (hev_spec_sheet_*). */
/* public API only: this file includes hevsim.h, cli_base.h and cli_opts.h
 * of the project, nothing else (tests/api_test.sh checks it). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli_base.h"

static const cli_opt new_opts[] = {
    {"name", 'n', "NAME", 0, "the vehicle's name in the file (default: derived)", NULL},
    {"set", 's', "KEY=VALUE", CLI_REPEAT, "a rating (ratings.KEY=VALUE, hevsim keys ratings) or, after the "
     "derivation, any other parameter (SECTION.KEY=VALUE); repeatable", NULL},
    {"fastsim", 'f', "FILE", CLI_FILE, "take ARCH and ratings from a FASTSim 2 vehicle file (YAML, or FASTSim's "
     "vehicle CSV when FILE ends in .csv); --set still overrides them", NULL},
    {0}};

const cli_command cli_cmd_vehicles_new = {
    "vehicles new", "ARCH [--name NAME] [--set ratings.KEY=VALUE]... [--set SECTION.KEY=VALUE]...",
    "a complete vehicle file derived from spec-sheet ratings",
    "Prints a complete vehicle file (YAML) derived from spec-sheet data: ARCH is\n"
    "conventional, bev, series, parallel or powersplit (series: with nv_rpm_per_mph\n"
    "the engine lock-up of Honda's two-motor hybrid at that N/V); ratings.* keys\n"
    "give what a spec\n"
    "sheet or EPA's test-car list gives (hevsim keys ratings): mass_kg, road_load\n"
    "(physics, abc or epa) with a_N/b_N_per_mps/c_N_per_mps2 or drag_coefficient,\n"
    "frontal_area_m2, rolling_c0; axle; engine_power_kW, displacement_L,\n"
    "engine_tech (pfi, di, turbo_di, atkinson, diesel); transmission (at, dct, cvt,\n"
    "manual, fixed), gears, final_drive, nv_rpm_per_mph; motor_power_kW,\n"
    "battery_kWh, battery_power_kW, motor_type (pmsm, induction), motor_position\n"
    "(parallel: p2 behind a clutch, or p1 on the crankshaft as Honda's IMA),\n"
    "motor_axle (hybrids: drive, or front / rear for a through-the-road hybrid),\n"
    "torque_converter (a p2 parallel's automatic keeps its converter behind the motor),\n"
    "cold_gearbox (a parallel's stepped gearbox cold at the key-on, as a conventional car's).\n"
    "Everything else is derived; the header lists each derived value and the rule\n"
    "it came from (docs/validation.md). Other\n"
    "--set keys (body.mass_kg, ...) then override the derived file. The output\n"
    "loads back unchanged: hevsim run FILE ... reads exactly these values.\n\n"
    "--fastsim FILE (no ARCH) reads a FASTSim 2 vehicle file, YAML or its vehicle\n"
    "CSV (FILE.csv: columns 'Param Name' and 'Param Value', snake_case or the\n"
    "older camelCase names): veh_pt_type (Conv, HEV/PHEV as a P2 parallel\n"
    "hybrid, BEV), veh_override_kg (required), drag_coef, frontal_area_m2,\n"
    "wheel_rr_coef, wheel_radius_m, fc_max_kw, fc_eff_type, mc_max_kw,\n"
    "ess_max_kwh, ess_max_kw become ratings; min_soc, max_soc, aux_kw,\n"
    "trans_eff, max_regen override the derived file; fc_eff_map over\n"
    "fc_pwr_out_perc becomes engine.fuel_map (BSFC from efficiency at the\n"
    "fraction of peak power, on the derived full-load envelope) with idle_fc_kw\n"
    "as engine.idle_fuel_gps, mc_eff_map over mc_pwr_out_perc becomes\n"
    "motor.efficiency_map (motor + controller: inverter_efficiency 1); the\n"
    "*_peak_eff_override keys scale them. Every other key (component masses,\n"
    "thermal, FASTSim's control tunings) is named in a warning.\n",
    new_opts,
    "example:\n"
    "  hevsim vehicles new conventional --set ratings.mass_kg=1417.5 \\\n"
    "    --set ratings.road_load=epa --set ratings.a_N=90.61 \\\n"
    "    --set ratings.b_N_per_mps=2.1057 --set ratings.c_N_per_mps2=0.37924 \\\n"
    "    --set ratings.engine_power_kW=115.6 --set ratings.transmission=at \\\n"
    "    --set ratings.gears=6 --set ratings.final_drive=3.59 \\\n"
    "    --set ratings.nv_rpm_per_mph=29.1 > mazda3.yaml\n"
    "  hevsim vehicles new --fastsim 2012_Ford_Fusion.yaml > fusion.yaml\n",
    0, 1, "ARCH", 0};

typedef struct new_args {
  const char *name, *fastsim, *arch;
  const char *sets[256], *rsets[256]; /* other --set, ratings.* --set (after the FASTSim file) */
  int nsets, nrsets;
} new_args;

static int new_opt(void *ctx, const cli_opt *o, const char *v) {
  new_args *a = ctx;
  if (o->key == 'n') return a->name = v, CLI_OK;
  if (o->key == 'f') return a->fastsim = v, CLI_OK;
  int r = !strncmp(v, "ratings.", 8);
  if ((r ? a->nrsets : a->nsets) == 256) return cli_error(CLI_USAGE, "vehicles new: more than 256 --set");
  if (r) a->rsets[a->nrsets++] = v;
  else a->sets[a->nsets++] = v;
  return CLI_OK;
}

/* The command line and the spec sheet of ARCH (a bad ARCH exits 2). */
static int parse(int argc, char **argv, new_args *a, hev_spec_sheet **s) {
  cli_args pa;
  int rc = cli_parse(&cli_cmd_vehicles_new, argc, argv, &pa, new_opt, a);
  if (rc) return rc;
  if (a->fastsim && pa.npos)
    return cli_error(CLI_USAGE, "vehicles new: ARCH '%s' with --fastsim: the FASTSim file's veh_pt_type "
                     "gives it", pa.pos[0]);
  if (!a->fastsim && !pa.npos) return cli_error(CLI_USAGE, "vehicles new: ARCH missing (or --fastsim FILE)");
  a->arch = a->fastsim ? NULL : pa.pos[0];
  if (hev_spec_sheet_new(a->arch, s)) return cli_api_failed(CLI_USAGE, *s ? hev_spec_sheet_errmsg(*s) : NULL);
  return CLI_OK;
}

/* The FASTSim file into the sheet, its overrides ahead of the user's --set. */
static int from_fastsim(new_args *a, hev_spec_sheet *s) {
  if (hev_spec_sheet_read_fastsim(s, a->fastsim)) return cli_api_failed(CLI_FAIL, hev_spec_sheet_errmsg(s));
  const char *unmapped = hev_spec_sheet_fastsim_text(s, "unmapped"), *notes = hev_spec_sheet_fastsim_text(s, "notes");
  if (unmapped[0])
    fprintf(stderr, "hevsim: warning: %s: FASTSim keys not mapped (no hevsim equivalent): %s\n", a->fastsim,
            unmapped);
  if (notes[0]) cli_note("%s: %s", a->fastsim, notes);
  int n = hev_spec_sheet_fastsim_set_count(s);
  if (a->nsets + n > 256) return cli_error(CLI_USAGE, "vehicles new: more than 256 --set");
  memmove(a->sets + n, a->sets, (size_t)a->nsets * sizeof a->sets[0]);
  for (int i = 0; i < n; i++) a->sets[i] = hev_spec_sheet_fastsim_set(s, i);
  a->nsets += n;
  return CLI_OK;
}

static int ratings_sets(const new_args *a, hev_spec_sheet *s) {
  for (int i = 0; i < a->nrsets; i++)
    if (hev_spec_sheet_assign(s, a->rsets[i])) return cli_api_failed(CLI_USAGE, hev_spec_sheet_errmsg(s));
  return CLI_OK;
}

/* The derived vehicle with the other --set changes, checked, printed. */
static int derive_and_print(const new_args *a, hev_spec_sheet *s) {
  hev_vehicle *v = NULL;
  int rc = CLI_OK;
  if (hev_spec_sheet_derive(s, a->name, &v)) rc = cli_api_failed(CLI_USAGE, hev_spec_sheet_errmsg(s));
  else if (hev_spec_sheet_apply_fastsim(s, v)) rc = cli_api_failed(CLI_FAIL, hev_spec_sheet_errmsg(s));
  for (int i = 0; !rc && i < a->nsets; i++)
    if (hev_vehicle_assign(v, a->sets[i])) rc = cli_api_failed(CLI_USAGE, hev_vehicle_errmsg(v));
  if (!rc && hev_vehicle_validate(v)) rc = cli_api_failed(CLI_USAGE, hev_vehicle_errmsg(v));
  const char *yaml = rc ? NULL : hev_vehicle_yaml(v);
  if (!rc && !yaml) rc = cli_api_failed(CLI_FAIL, hev_vehicle_errmsg(v));
  if (!rc) {
    printf("# Derived by 'hevsim vehicles new %s' from %s%s; rules (docs/validation.md):\n",
           a->fastsim ? "--fastsim" : a->arch, a->fastsim ? "the FASTSim file " : "ratings",
           a->fastsim ? a->fastsim : "");
    /* a stdout write error is main's close_stdout's to report, once */
    fputs(hev_spec_sheet_notes(s), stdout);
    fputs(yaml, stdout);
  }
  hev_vehicle_free(v);
  return rc;
}

int cmd_vehicles_new(int argc, char **argv) {
  new_args a = {.name = "derived"};
  hev_spec_sheet *s = NULL;
  int rc = parse(argc, argv, &a, &s);
  if (rc) {
    hev_spec_sheet_free(s);
    return rc < 0 ? CLI_OK : rc;
  }
  if (a.fastsim) rc = from_fastsim(&a, s);
  if (!rc) rc = ratings_sets(&a, s);
  double mass = 0;
  if (!rc && a.fastsim && (hev_spec_sheet_get(s, "mass_kg", &mass) || !(mass > 0)))
    rc = cli_error(CLI_FAIL, "%s: FASTSim key veh_override_kg is empty or missing: hevsim does not add "
                   "FASTSim's component masses (glider_kg, fc_base_kg, ...); give the test mass there or "
                   "with --set ratings.mass_kg=KG", a.fastsim);
  if (!rc) rc = derive_and_print(&a, s);
  hev_spec_sheet_free(s);
  return rc;
}
