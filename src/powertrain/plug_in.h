/* A hybrid's plug (battery.plug_in) against what its controller does. */
#ifndef HEVSIM_PLUG_IN_H
#define HEVSIM_PLUG_IN_H

#include "hevsim/vehicle.h"

/* The SOC a hybrid's controller sustains the charge at (what a
 * charge-depleting test from battery.soc_max drives the pack down to), with
 * the key that sets it in *key: parallel_control.cd_soc_min with
 * charge_depleting, else its soc_target; split_control.soc_target;
 * series_control.soc_low (thermostat: the engine starts below it) or
 * soc_top (max_soc, load_follow). NAN for a vehicle that is not a hybrid. */
double hev__sustain_soc(const hev_vehicle_params *v, const char **key);

/* battery.plug_in and the controller agree: a controller that depletes the
 * charge first (parallel_control.charge_depleting) is a plug-in's, and a
 * plug-in's controller sustains below battery.soc_max (else it could not
 * deplete a full pack: no charge-depleting range) and is not the series
 * max_soc strategy (its engine follows the demand at any SOC). HEV_OK or
 * HEV_EINVAL naming the keys. */
int hev__plug_in_check(const hev_vehicle_params *v, hev_err *e);

#endif
