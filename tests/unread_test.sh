#!/bin/sh
# Issue 14 item 10, the general rule: a key that a vehicle file, --set, a
# sweep --param or a ratings --set gives and the configuration would not read
# is refused with the key named; a section kept for another kind of run is
# said on stderr, an error with --strict-keys. Each rule is checked both
# ways: refused where unread, accepted where the selector reads it.
# Usage: sh tests/unread_test.sh BUILD_DIR   (from the repository root)
build=${1:-build}
bin="$build/hevsim"
case $bin in /*) ;; *) bin="$(pwd)/$bin" ;; esac
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
n=0 fails=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
nok() { n=$((n + 1)); fails=$((fails + 1)); echo "not ok $n - $1"; sed 's/^/#   /' "$tmp/err"; }
# refused DESC KEY RC CMD...: exit RC, stderr names KEY and "not read".
refused() {
  desc=$1; key=$2; want=$3; shift 3
  "$@" > "$tmp/out" 2> "$tmp/err"; rc=$?
  if [ $rc -eq "$want" ] && grep -q -- "$key" "$tmp/err" && grep -q "not read" "$tmp/err"; then ok "$desc"
  else echo "# rc=$rc (wanted $want, stderr naming $key)"; nok "$desc"; fi
}
accepted() {
  desc=$1; shift
  "$@" > "$tmp/out" 2> "$tmp/err"; rc=$?
  if [ $rc -eq 0 ]; then ok "$desc"; else echo "# rc=$rc"; nok "$desc"; fi
}
run="$bin run"
C="--cycle hwfet --no-cs"

# --- --set: a key the selector does not read (exit 2) ------------------------
refused "gearbox.cvt_ratio_min on an automatic" "gearbox.cvt_ratio_min" 2 $run midsize-sedan $C --set gearbox.cvt_ratio_min=0.5
accepted "gearbox.cvt_ratio_min on a cvt" $run midsize-sedan $C --set gearbox.type=cvt --set gearbox.torque_converter=false --set gearbox.cvt_ratio_min=0.5
refused "gearbox.shift_hysteresis on a fixed gear" "gearbox.shift_hysteresis" 2 $run midsize-bev $C --set gearbox.shift_hysteresis=0.2
refused "gearbox.tc_lockup_gear without a torque converter" "gearbox.tc_lockup_gear" 2 $run midsize-sedan $C --set gearbox.torque_converter=false --set gearbox.tc_lockup_gear=2
accepted "gearbox.torque_converter on a P2 parallel hybrid's automatic (behind the motor)" $run sonata-hybrid $C --set gearbox.torque_converter=true
refused "gearbox.tc_stall_at_stop on a P2 parallel hybrid (its engine stops at rest)" "gearbox.tc_stall_at_stop" 2 $run sonata-hybrid $C --set gearbox.torque_converter=true --set gearbox.tc_stall_at_stop=true
refused "gearbox.torque_converter on a power split (no converter model)" "gearbox.torque_converter" 2 $run prius-like $C --set gearbox.torque_converter=true
refused "gearbox.tc_stall_at_stop on a power split" "gearbox.tc_stall_at_stop" 2 $run prius-like $C --set gearbox.tc_stall_at_stop=true
accepted "gearbox.torque_converter on a conventional automatic" $run midsize-sedan $C --set gearbox.torque_converter=true
accepted "thermal.gearbox_model on a P2 parallel hybrid's automatic (the cold transmission)" $run sonata-hybrid $C --set thermal.gearbox_model=true --set thermal.gearbox_cold_spin_Nm=0.4
refused "thermal.gearbox_model on a power split (no stepped gearbox)" "thermal.gearbox_model" 2 $run prius-like $C --set thermal.gearbox_model=true
refused "motor.dc_voltage_V on a generic PMSM" "motor.dc_voltage_V" 2 $run midsize-bev $C --set motor.dc_voltage_V=300
refused "generator.dc_kT_NmpA (motor schema in another section)" "generator.dc_kT_NmpA" 2 $run prius-like $C --set generator.dc_kT_NmpA=0.5
refused "motor.peak_efficiency with model map" "motor.peak_efficiency" 2 $run midsize-bev $C --set motor.model=map --set motor.peak_efficiency=0.9
accepted "motor.peak_efficiency on a generic PMSM" $run midsize-bev $C --set motor.peak_efficiency=0.94
refused "engine.willans_e with default_map atkinson" "engine.willans_e" 2 $run midsize-sedan $C --set engine.willans_e=0.4
refused "engine.fuel_map_kind without a fuel_map" "engine.fuel_map_kind" 2 $run midsize-sedan $C --set engine.fuel_map_kind=rate_gps
refused "battery.r1_ohm on an Rint cell" "battery.r1_ohm" 2 $run midsize-bev $C --set battery.r1_ohm=0.001
refused "battery.filter_tau_s on a plain Shepherd cell" "battery.filter_tau_s" 2 $run midsize-bev $C --set battery.model=shepherd --set battery.filter_tau_s=10
refused "battery.ha_WpK with battery.thermal off" "battery.ha_WpK" 2 $run midsize-bev $C --set battery.ha_WpK=5
refused "battery.t_ref_K without an Arrhenius constant" "battery.t_ref_K" 2 $run midsize-bev $C --set battery.t_ref_K=300
refused "body.coast_a_N with road_load physics" "body.coast_a_N" 2 $run midsize-bev $C --set body.coast_a_N=100
refused "body.air_density_kgpm3 with road_load abc" "body.air_density_kgpm3" 2 $run midsize-bev $C --set body.road_load=abc --set body.coast_a_N=100 --set body.coast_b_N_per_mps=1 --set body.coast_c_N_per_mps2=0.4 --set body.air_density_kgpm3=1.1
refused "aux.alternator_efficiency on a BEV" "aux.alternator_efficiency" 2 $run midsize-bev $C --set aux.alternator_efficiency=0.5
accepted "aux.alternator_efficiency on a conventional car" $run midsize-sedan $C --set aux.alternator_efficiency=0.5
refused "control.stop_start on a hybrid" "control.stop_start" 2 $run prius-like $C --set control.stop_start=true
refused "parallel_control.sc_speed_min_rpm on a p2 layout" "parallel_control.sc_speed_min_rpm" 2 $run sonata-hybrid $C --set parallel_control.sc_speed_min_rpm=1400
refused "parallel_control.assist_soc_min on a p2 layout" "parallel_control.assist_soc_min" 2 $run sonata-hybrid $C --set parallel_control.assist_soc_min=0.7
refused "parallel_control.cd_soc_min without charge depleting" "parallel_control.cd_soc_min" 2 $run sonata-hybrid $C --set parallel_control.cd_soc_min=0.3
refused "series_control.soc_low with strategy max_soc" "series_control.soc_low" 2 $run series-lecture $C --set series_control.soc_low=0.4
accepted "series_control.soc_low with strategy thermostat" $run series-lecture $C --set series_control.strategy=thermostat --set series_control.soc_low=0.4
refused "dcdc.loss_k with loss_model efficiency" "dcdc.loss_k" 2 $run fuelcell-car $C --set dcdc.loss_k=0.01
refused "hybrid_store.split_tau_s with connection parallel" "hybrid_store.split_tau_s" 2 $run fuelcell-uc $C --set hybrid_store.connection=parallel --set hybrid_store.split_tau_s=5
refused "uc_dcdc.efficiency with connection parallel" "uc_dcdc.efficiency" 2 $run fuelcell-uc $C --set hybrid_store.connection=parallel --set uc_dcdc.efficiency=0.9

# --- a file key that a --set makes unread: a warning, --strict-keys an error -
$run midsize-sedan $C --set gearbox.type=cvt --set gearbox.torque_converter=false > /dev/null 2> "$tmp/err"
[ $? -eq 0 ] && grep -q "warning: vehicle 'midsize-sedan': key 'gearbox.ratios' of the file is not read once --set" "$tmp/err" &&
  ok "--set gearbox.type=cvt beside the file's ratios: a warning naming gearbox.ratios" || nok "spare file key warning"
refused "the same with --strict-keys" "gearbox.ratios" 2 $run midsize-sedan $C --set gearbox.type=cvt --set gearbox.torque_converter=false --strict-keys

# --- a vehicle file (exit 1), with the file named ---------------------------
"$bin" vehicles show fuelcell-car > "$tmp/fc.yaml"
sed 's/^fuelcell:$/fuelcell:\n  bop_curve:\n    gross_kW: [0, 50, 120]\n    bop_kW: [0.4, 3, 8]/' "$tmp/fc.yaml" > "$tmp/fc_bop.yaml"
refused "a file: fuelcell.bop_fraction beside a bop_curve" "fuelcell.bop_fraction" 1 $run "$tmp/fc_bop.yaml" $C
"$bin" vehicles show midsize-sedan > "$tmp/sedan.yaml"
sed 's/^gearbox:$/gearbox:\n  cvt_ratio_min: 0.5/' "$tmp/sedan.yaml" > "$tmp/cvt_key.yaml"
refused "a file: gearbox.cvt_ratio_min on an automatic" "gearbox.cvt_ratio_min" 1 $run "$tmp/cvt_key.yaml" $C
grep -q "cvt_key.yaml" "$tmp/err" && ok "the message names the file" || nok "the message names the file"

# --- the writer prints only keys that are read: every built-in loads back ----
bad=""
for v in $("$bin" vehicles | awk '{print $1}'); do
  "$bin" vehicles show "$v" > "$tmp/v.yaml" && "$bin" vehicles show "$tmp/v.yaml" > "$tmp/v2.yaml" 2> "$tmp/err" &&
    cmp -s "$tmp/v.yaml" "$tmp/v2.yaml" || bad="$bad $v"
done
[ -z "$bad" ] && ok "vehicles show of every built-in loads back unchanged" || { echo "# $bad"; nok "vehicles show loads back"; }
grep -q "cvt_" "$tmp/sedan.yaml" && nok "vehicles show omits unread keys (cvt_* of an automatic)" || ok "vehicles show omits unread keys (cvt_* of an automatic)"

# --- a sweep --param on a key that is not read is refused before running ----
refused "sweep --param on an unread key" "gearbox.cvt_ratio_min" 2 "$bin" sweep midsize-sedan --cycle hwfet --param gearbox.cvt_ratio_min=0.4:0.6:0.1 --db "$tmp/s.db" --csv "$tmp/s.csv"
[ ! -e "$tmp/s.csv" ] && [ ! -s "$tmp/s.db" ] && ok "no sweep output written" || nok "no sweep output written"

# --- ratings (vehicles new): keys the ratings path would not read -----------
new="$bin vehicles new"
refused "ratings.engine_power_kW on a bev" "ratings.engine_power_kW" 2 $new bev --set ratings.mass_kg=1600 --set ratings.motor_power_kW=150 --set ratings.engine_power_kW=100
refused "ratings.gears on a cvt" "ratings.gears" 2 $new conventional --set ratings.mass_kg=1500 --set ratings.engine_power_kW=110 --set ratings.transmission=cvt --set ratings.gears=6
accepted "ratings.gears on an automatic" $new conventional --set ratings.mass_kg=1500 --set ratings.engine_power_kW=110 --set ratings.transmission=at --set ratings.gears=6
refused "ratings.a_N with road_load physics" "ratings.a_N" 2 $new conventional --set ratings.mass_kg=1500 --set ratings.engine_power_kW=110 --set ratings.a_N=120
refused "ratings.drag_coefficient with road_load epa" "ratings.drag_coefficient" 2 $new conventional --set ratings.mass_kg=1500 --set ratings.engine_power_kW=110 --set ratings.road_load=epa --set ratings.a_N=120 --set ratings.b_N_per_mps=1 --set ratings.c_N_per_mps2=0.4 --set ratings.drag_coefficient=0.3
refused "ratings.battery_kWh on a conventional car" "ratings.battery_kWh" 2 $new conventional --set ratings.mass_kg=1500 --set ratings.engine_power_kW=110 --set ratings.battery_kWh=1.5
refused "ratings.transmission on a powersplit" "ratings.transmission" 2 $new powersplit --set ratings.mass_kg=1500 --set ratings.engine_power_kW=72 --set ratings.transmission=at
for a in conventional parallel powersplit; do
  $new $a --set ratings.mass_kg=1500 --set ratings.engine_power_kW=100 > "$tmp/n.yaml" 2> "$tmp/err" &&
    "$bin" vehicles show "$tmp/n.yaml" > /dev/null 2>> "$tmp/err"
  [ $? -eq 0 ] && ok "vehicles new $a output loads back" || nok "vehicles new $a output loads back"
done

# --- sections kept for another kind of run: a warning, --strict-keys an error
$run erickshaw $C > /dev/null 2> "$tmp/err"; rc=$?
[ $rc -eq 0 ] && grep -q "warning: vehicle 'erickshaw': section 'pmsm' is not read by this run" "$tmp/err" &&
  ok "pmsm section in a backward run: a warning" || nok "pmsm section in a backward run: a warning"
refused "pmsm section in a backward run with --strict-keys" "section 'pmsm'" 2 $run erickshaw $C --strict-keys
$run erickshaw $C --mode forward --strict-keys > /dev/null 2> "$tmp/err"
[ $? -eq 0 ] && ! grep -q "pmsm" "$tmp/err" && ok "pmsm section in a forward run is read: no warning" || nok "pmsm read in forward mode"
refused "thermal section in hevsim run with --strict-keys" "section 'thermal'" 2 $run midsize-sedan $C --set thermal.ac_cop=2.5 --strict-keys

[ "$fails" -eq 0 ]
