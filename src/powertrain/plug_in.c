/* A hybrid's plug (battery.plug_in) against what its controller does. */
#include "powertrain/plug_in.h"

#include <math.h>

static int hybrid(const hev_vehicle_params *v) {
  return v->present[HEV_SEC_ENGINE] && v->present[HEV_SEC_BATTERY];
}

static double series_soc(const hev_series_control_params *s, const char **key) {
  if (s->strategy == HEV_SERIES_THERMOSTAT) return *key = "series_control.soc_low", s->soc_low;
  return *key = "series_control.soc_top", s->soc_top;
}

double hev__sustain_soc(const hev_vehicle_params *v, const char **key) {
  *key = "";
  if (!hybrid(v)) return NAN;
  switch (v->info.architecture) {
  case HEV_ARCH_PARALLEL:
    if (v->parallel_control.charge_depleting)
      return *key = "parallel_control.cd_soc_min", v->parallel_control.cd_soc_min;
    return *key = "parallel_control.soc_target", v->parallel_control.soc_target;
  case HEV_ARCH_POWERSPLIT: return *key = "split_control.soc_target", v->split_control.soc_target;
  case HEV_ARCH_SERIES: return series_soc(&v->series_control, key);
  default: return NAN;
  }
}

int hev__plug_in_check(const hev_vehicle_params *v, hev_err *e) {
  if (!hybrid(v)) return HEV_OK;
  const hev_battery_params *b = &v->battery;
  if (v->info.architecture == HEV_ARCH_PARALLEL && v->parallel_control.charge_depleting &&
      !b->plug_in)
    return hev_error_set(e, HEV_EINVAL, "parallel_control.charge_depleting: a controller that "
                         "depletes the charge first is a plug-in's: set battery.plug_in: true "
                         "(the pack charges from the grid)");
  /* max_soc runs the engine with the bus demand at any SOC (it stops only
     below engine_off_power_kW above soc_top): from a full pack series-lecture's
     first UDDS was already charge sustaining, a charge-depleting range of 0 */
  if (b->plug_in && v->info.architecture == HEV_ARCH_SERIES &&
      v->series_control.strategy == HEV_SERIES_MAX_SOC)
    return hev_error_set(e, HEV_EINVAL, "battery.plug_in: series_control.strategy max_soc runs "
                         "the engine with the demand at any SOC: it cannot deplete the charge "
                         "(no charge-depleting range); use thermostat or load_follow");
  const char *key;
  double s = hev__sustain_soc(v, &key);
  if (b->plug_in && isfinite(s) && !(s < b->soc_max))
    return hev_error_set(e, HEV_EINVAL, "battery.plug_in: the controller sustains the charge at "
                         "SOC %g (%s), not below battery.soc_max %g: it cannot deplete a full "
                         "pack (no charge-depleting range); set %s below soc_max",
                         s, key, b->soc_max, key);
  return HEV_OK;
}
