/* Validation against measured chassis-dynamometer results: read a vehicle
 * table and a result table in the format of EPA's test-car list as kept in
 * ../shared/validation (vehicles.csv, results.csv), build every vehicle
 * through the ratings path (ratings.h), run every cycle with a measured
 * result, and compare consumption: error = simulated / measured - 1.
 *
 * Cycles: FTP75 (the FTP-75 procedure of procedure.h, cold start and
 * 0.43/0.57 composite, against the measured composite), HWFET, US06, SC03 (with the air-conditioning load, if any), and BEV UDDS /
 * HWFET at the wall (AC energy through the charger efficiency). Hybrids are
 * compared charge-balanced (SAE J1711: the FTP75 and SC03 procedures, the
 * HWFET and US06 runs from the initial SOC they end at; a linear correction
 * to zero net battery energy only where that iteration does not converge);
 * PHEV charge-depleting tests are listed as skipped. */
#ifndef HEVSIM_VALIDATE_H
#define HEVSIM_VALIDATE_H

#include <stdio.h>

#include "hevsim/error.h"
#include "hevsim/ratings.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HEV_VAL_ID_MAX 96

typedef enum hev_val_class {
  HEV_VAL_CONV, HEV_VAL_HEV, HEV_VAL_PHEV, HEV_VAL_BEV, HEV_VAL_CLASS_N
} hev_val_class;
const char *hev_val_class_name(int c); /* "Conv", "HEV", "PHEV", "BEV" */

/* One vehicle x cycle comparison. Consumption units: L/100 km of test fuel
 * for fuel, Wh/km AC at the wall for electricity. */
typedef struct hev_val_row {
  char id[HEV_VAL_ID_MAX];
  int cls;                 /* hev_val_class */
  char cycle[16];          /* as in results.csv: FTP75, HWFET, US06, SC03, UDDS */
  char sim_cycle[16];      /* what was run: ftp75 (the procedure), udds, hwfet, us06, sc03 */
  char unit[16];           /* "L/100km" or "Wh/km" */
  int n_tests;             /* measured tests averaged */
  double measured, simulated, error;
  double miss_max_mps;     /* trace miss, largest */
  double cold_penalty;     /* FTP75 rows: hot UDDS mpg / composite - 1 (procedure.h) */
  int nbags;               /* FTP75 rows: bags simulated (3, or 4 with a battery) */
  double bag_mpg[4];       /* FTP75 rows: each bag's mpg (not SOC-corrected, as measured) */
  int charge_ok;           /* hybrids: SAE J1711 balance reached (FTP75, SC03: net energy within
                              tolerance; HWFET, US06: the iteration converged); 1 without a battery */
  double nec_S;            /* FTP75, SC03 not within: > 0 when corrected to zero net energy (SAE
                              J1711 Appendix C regression, procedure.h), the slope; nec the raw NEC */
  double nec;
  double ac_compressor_W;  /* SC03 rows: the cabin model's mean compressor power (procedure.h) */
  double gearbox_K_start;  /* Conv HWFET rows: transmission oil at the measured HFET's start (NAN:
                              no thermal.gearbox_model), after the FTP-75 (procedure.h) */
  double gearbox_fuel;     /* Conv HWFET rows: the cold transmission's share of the HFET's fuel */
  double road_Wh_per_km;   /* BEV rows: road load (aero + rolling + grade) at the wheels, simulated */
  double road_share;       /* BEV rows: road_Wh_per_km / measured wall energy (a wall-to-wheel
                              efficiency the measurement implies at least) */
  int doubtful;            /* BEV rows: road_share above HEV_VAL_WALL_TO_WHEEL_MAX */
  int excluded;            /* BEV rows: a row of the same configuration is doubtful, so its
                              road-load targets contradict its measurements: compared and
                              listed, but left out of the class statistics (said in the note) */
  double stored_per_dc;    /* BEV UDDS/HWFET rows: the SAE J1634 multi-cycle test's stored over
                              DC energy, which the cycle's DC energy is booked with (0: the
                              derived pack cannot complete it, single-cycle bookkeeping) */
  int ok;                  /* 0: not simulated (note says why) */
  char note[512];
} hev_val_row;

/* The best wall-to-wheel efficiency a BEV can have on a cycle, aux load
 * left out: a 0.90 wall-to-battery charge (the top of the 85-90 % of level-2
 * charging, ../shared/validation/README.md), the 0.94 motor + inverter
 * system peak ORNL measured on the 2012 Nissan Leaf (AMR 2013 APE006) at
 * every point, a 0.97 reduction: 0.90 x 0.94 x 0.97 = 0.82. A measurement
 * whose road load (which a cycle from rest to rest must at least supply at
 * the wheels) exceeds this share of it contradicts its own road-load
 * targets: the row is compared but said to be doubtful, and every row of
 * that configuration (they rest on the same targets) is left out of the
 * class statistics (hev_val_row.excluded). */
#define HEV_VAL_WALL_TO_WHEEL_MAX (0.90 * 0.94 * 0.97)

/* Summary per class and cycle (cycle "all" = every cycle of the class): n,
 * median and mean over the compared rows not excluded; n_excluded rows left
 * out, and the median and mean with them (= the others when none is). */
typedef struct hev_val_stat {
  int cls;
  char cycle[16];
  int n, n_excluded;
  double median_abs_error, mean_error;
  double median_abs_error_all, mean_error_all;
} hev_val_stat;

typedef struct hev_val_result {
  int n, cap;
  hev_val_row *rows;
  int n_stats;
  hev_val_stat stats[HEV_VAL_CLASS_N * 8];
  double charger_efficiency; /* used for the wall energy of BEVs */
} hev_val_result;

#define HEV_VAL_SET_MAX 16
typedef struct hev_val_options {
  double charger_efficiency; /* NAN: the battery's charger_efficiency default */
  /* Assignments "[CLASS:]key=value" made on each row's derived vehicle after
     the ratings path (CLASS Conv, HEV, PHEV or BEV: that class's rows only;
     none: every row), then checked as a vehicle file is (a key the vehicle
     does not read is refused); each must change at least one row. The
     strings are the caller's. */
  int n_set;
  const char *set[HEV_VAL_SET_MAX];
} hev_val_options;
hev_val_options hev_val_options_default(void);
/* An assignment of hev_val_options.set on its own: a known class (if any),
 * key and value (on the default vehicle); HEV_OK, or an error naming it.
 * Whether each row's vehicle reads the key is checked by hev_validate. */
int hev_val_set_check(const char *assignment, hev_err *e);

/* Run the whole set. Errors name the file, line and column. The caller
 * frees *out with hev_val_free. */
int hev_validate(const char *vehicles_csv, const char *results_csv, const hev_val_options *o,
                 hev_val_result **out, hev_err *e);
void hev_val_free(hev_val_result *r);

/* The ratings a vehicles.csv row gives (for `hevsim vehicles new` users who
 * start from the same table): a row as column-name/value pairs. */
int hev_val_ratings_from_row(const char *const *names, const char *const *values, int ncol,
                             int diesel, hev_ratings *r, int *cls, hev_err *e);
/* Where hev_val_ratings_from_row replaces what a column of the row gives by
 * a maker's published description (validate_map.c: the transmission of
 * Porsche's Panamera / Cayenne hybrids, the McLaren P1 and the Acura RLX
 * Sport Hybrid by make and model; the P1's layout, p1, with hybrid_layout
 * empty; the BMW i8's and Volvo T8's motor axle with motor_axle empty, where
 * the drive column says all-wheel drive): "NAME 'value' -> what (why)" (an
 * empty cell "NAME (empty) -> ..."),
 * "; " between them, into buf (empty: none; cut at n). Returns how many. */
int hev_val_row_facts(const char *const *names, const char *const *values, int ncol, char *buf,
                      size_t n);

/* Writers: the row table and summary as text, as one JSON object
 * {"rows": [...], "summary": [...]}, and the rows and summary as CSV. */
int hev_val_write_text(FILE *f, const hev_val_result *r);
int hev_val_write_json(FILE *f, const hev_val_result *r);
int hev_val_write_rows_csv(FILE *f, const hev_val_result *r);
int hev_val_write_summary_csv(FILE *f, const hev_val_result *r);

/* Each rule strategy's gap to dynamic programming (hevsim dp-gap): every
 * HEV/PHEV row of a vehicles.csv built through the ratings path as above,
 * on each cycle: the rule charge-sustaining (the SAE J1711 balanced run,
 * what validate compares), DP with the final SOC at least the initial one;
 * gap = rule / DP - 1 (>= 0 up to the DP's grid error and its final-SOC
 * surplus, dp_soc_gain). */
typedef struct hev_val_dp_options {
  int grid;                  /* DP SOC points; 0 = 200 */
  int n_cycles;              /* 0 = udds, hwfet, us06 */
  const char *const *cycles; /* built-in cycle names */
} hev_val_dp_options;

typedef struct hev_val_dp_row {
  char id[HEV_VAL_ID_MAX];
  int cls;
  char cycle[16];
  char layout[16]; /* the ratings path's layout: powersplit, series, p1 (IMA), p2, ... */
  double rule_L_per_100km, dp_L_per_100km, gap, dp_soc_gain;
  int ok;
  char note[160];
} hev_val_dp_row;

typedef struct hev_val_dp_stat {
  int cls;
  char cycle[16];
  int n;
  double median_gap, mean_gap;
} hev_val_dp_stat;

typedef struct hev_val_dp_result {
  int n, cap, grid;
  hev_val_dp_row *rows;
  int n_stats;
  hev_val_dp_stat stats[2 * 9];
} hev_val_dp_result;

int hev_val_dp_gap(const char *vehicles_csv, const hev_val_dp_options *o,
                   hev_val_dp_result **out, hev_err *e);
void hev_val_dp_free(hev_val_dp_result *r);
int hev_val_dp_write_text(FILE *f, const hev_val_dp_result *r);

#ifdef __cplusplus
}
#endif

#endif
