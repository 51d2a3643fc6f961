# A parallel (P2) plug-in hybrid on the mid-size sedan (data/vehicles/
# midsize-sedan.yaml): 80 kW motor in front of the 8-speed automatic and a
# 13 kWh pack, in the class of the 2019 BMW 330e (83 kW P2 motor in the
# ZF 8HP, 12 kWh gross). Charge depleting first, then sustaining.
name: phev-parallel
architecture: parallel
description: "P2 plug-in hybrid on the mid-size sedan: 151 kW engine, 80 kW P2 motor, 8-speed, 13 kWh"
body:
  mass_kg: 1786             # midsize-sedan 1631 kg + 155 kg pack, motor, charger (assumed)
  drag_coefficient: 0.28    # as midsize-sedan
  frontal_area_m2: 2.33
  rolling_c0: 0.009
  rolling_c1_s2pm2: 1.6e-6
  wheel_radius_m: 0.326
  rotating_mass_factor: 1.05
  axle: front
aux:
  power_kW: 0.3             # assumed, from the HV battery
control:
  regen_fraction: 0.9       # assumed
  regen_speed_min_kmh: 5
engine:
  power_kW: 151             # as midsize-sedan: Toyota A25A-FKS
  speed_rated_rpm: 6600
  speed_idle_rpm: 650
  speed_max_rpm: 6800
  default_map: atkinson
  fuel: gasoline
  fuel_cut: true
  start_energy_kJ: 1.2      # assumed: started by the P2 motor through the slipping clutch
gearbox:
  type: automatic
  ratios: [5.519, 3.184, 2.050, 1.492, 1.235, 1.000, 0.801, 0.673] # Toyota UA80E
  final_drive: 2.80
  efficiency: 0.92
motor:
  model: generic_pmsm
  power_kW: 80              # class of BMW 330e (83 kW, 265 N m)
  torque_Nm: 265            # BMW 330e e-motor
  speed_max_rpm: 7000       # assumed: above the engine's redline on the same shaft
  inverter_efficiency: 0.97 # assumed
parallel_control:
  layout: p2
  charge_depleting: true
  cd_soc_min: 0.2           # assumed: ~80 % of the pack usable
  soc_ev_min: 0.2           # charge sustaining band after depletion: 0.20-0.25
  soc_target: 0.25
  ev_speed_max_kmh: 60      # assumed (charge sustaining)
  ev_power_max_kW: 15       # assumed (charge sustaining)
battery:
  model: rint
  cells_series: 96          # 96s NMC, 355 V (assumed, as BMW/Hyundai PHEV packs)
  cells_parallel: 1
  capacity_Ah: 37           # 13.1 kWh (assumed, a 37 Ah prismatic cell)
  ocv_V: 3.7
  r0_ohm: 0.0012            # assumed
  soc_init: 0.95
  soc_min: 0.1
  soc_max: 0.95
  plug_in: true             # charged from the grid (the label's 600.311-12 plug-in values)
  p_max_discharge_kW: 100   # assumed
  p_max_charge_kW: 50       # assumed
