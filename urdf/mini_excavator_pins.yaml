# mini_excavator.yaml, converted by excavator convert to pin coordinates in mm, each body in its own frame.
# Every value is checked on load, as in the file it came from.
schema: excavator-pins/1
pins:
  unit: mm
  swing:
    axis: [0.0, 0.0]
    C1: [-846.9346675904989, -149.33743279356003]
    H1: [83.83784272432538, -256.6538839124226]
  bracket:
    frame: machine
    swing_pin: [0.0, 0.0]
    boom_pin: [72.59204623676312, 239.22874999288786]
    C2: [250.61771221787353, -2.2393892138863336]
  boom:
    boom_pin: [0.0, 0.0]
    stick_pin: [2070.0, 0.0]
    H2: [890.6348688038343, 267.71165546306923]
    C3: [1066.0155136929463, 693.1198678834431]
  stick:
    stick_pin: [0.0, 0.0]
    bucket_pin: [1050.0, 0.0]
    H3: [-231.00416650299792, 158.2310812016882]
    C4: [-24.926051007049367, 263.2290142239175]
    B1: [890.2120278021533, 8.234314840967052]
  bucket:
    bucket_pin: [0.0, 0.0]
    tooth_tip: [710.0, 0.0]
    B2: [-19.552972569160918, 148.7201441086904]
  link_B1H4:
    B1: [0.0, 0.0]
    H4: [300.0, 0.0]
  link_B2H4:
    B2: [0.0, 0.0]
    H4: [300.0, 0.0]
gravity: {value: 9.81, unit: m/s^2, symbol: g, assumption: standard gravity to 3 digits; eq. 16 names
    g without a value}
links:
  base:
    mass: {value: 31.87, unit: kg, symbol: m_1}
    com_distance: {value: 0.12, unit: m, symbol: l_0CG1}
    com_angle: {value: 34.24, unit: deg, symbol: α_1}
    com_side: {value: 1, unit: '1', symbol: sign(α_1), assumption: 'the swing bracket''s mass lies above
        its pin, towards the boom foot (point 1 is above point 0)'}
    inertia:
      value: [0.66, 0.47, 0.69, -0.05, 0.02, -0.04]
      unit: kg m^2
      symbol: I_1
  boom:
    mass: {value: 175.48, unit: kg, symbol: m_2}
    com_distance: {value: 1.03, unit: m, symbol: l_1CG2}
    com_angle: {value: 14.53, unit: deg, symbol: α_2}
    com_side: {value: 1, unit: '1', symbol: sign(α_2), assumption: a bent (banana) boom's centre of mass
        lies above the chord between its pins}
    inertia:
      value: [6.81, 76.55, 82.0, -0.95, 0, 0]
      unit: kg m^2
      symbol: I_2
  stick:
    mass: {value: 50.54, unit: kg, symbol: m_3}
    com_distance: {value: 0.35, unit: m, symbol: l_2CG3}
    com_angle: {value: 11.53, unit: deg, symbol: α_3}
    com_side: {value: 1, unit: '1', symbol: sign(α_3), assumption: the stick's rear extension and the
        cylinder lugs are on its top (+y) side}
    inertia:
      value: [0.54, 9.01, 9.36, -1.16, 0, 0]
      unit: kg m^2
      symbol: I_3
  bucket:
    mass: {value: 42.56, unit: kg, symbol: m_4}
    com_distance: {value: 0.29, unit: m, symbol: l_3CG4}
    com_angle: {value: 26.66, unit: deg, symbol: α_4}
    com_side: {value: 1, unit: '1', symbol: sign(α_4), assumption: 'the shell bulges to the +y side of
        the pin-to-tooth chord, below it in the carry pose, so that it holds the soil'}
    inertia:
      value: [1.46, 3.03, 2.3, -0.08, 0, 0]
      unit: kg m^2
      symbol: I_4
cylinders:
  swing:
    bore: {value: 60, unit: mm, symbol: D_1, assumption: 'swing cylinders of 1.5-2 t machines: 55-65 mm'}
    rod: {value: 30, unit: mm, symbol: d_1, assumption: rod about half the bore}
    min_length: {value: 0.665, unit: m, symbol: l_1 min, assumption: eq. 21 at the swing limit}
    max_length: {value: 1.12, unit: m, symbol: l_1 max, assumption: eq. 21 at the swing limit}
  boom:
    bore: {value: 70, unit: mm, symbol: D_2, assumption: 'boom cylinders of 1.5-2 t machines: 65-75 mm'}
    rod: {value: 40, unit: mm, symbol: d_2, assumption: 'rod a little over half the bore, for buckling'}
    min_length: {value: 0.725, unit: m, symbol: l_2 min, assumption: eq. 23 at the boom limit}
    max_length: {value: 1.18, unit: m, symbol: l_2 max, assumption: eq. 23 at the boom limit}
  stick:
    bore: {value: 60, unit: mm, symbol: D_3, assumption: 'arm cylinders of 1.5-2 t machines: 55-65 mm'}
    rod: {value: 35, unit: mm, symbol: d_3, assumption: rod a little over half the bore}
    min_length: {value: 0.985, unit: m, symbol: l_3 min, assumption: eq. 25 at the stick limit}
    max_length: {value: 1.48, unit: m, symbol: l_3 max, assumption: eq. 25 at the stick limit}
  bucket:
    bore: {value: 60, unit: mm, symbol: D_4, assumption: 'bucket cylinders of 1.5-2 t machines: 50-60
        mm'}
    rod: {value: 35, unit: mm, symbol: d_4, assumption: rod a little over half the bore}
    min_length: {value: 0.78, unit: m, symbol: l_4 min, assumption: eq. 29 at the bucket limit}
    max_length: {value: 1.185, unit: m, symbol: l_4 max, assumption: eq. 29 at the bucket limit}
circuit:
  relief_pressure: {value: 21, unit: MPa, symbol: p_relief, assumption: 'main relief of 1.5-2 t machines:
      20-24 MPa'}
  toggle_threshold: {value: 0.02, unit: m/rad, symbol: '|dl/dq| min', assumption: 'a cylinder whose lever
      arm |dl/dq| is under 2 cm needs over 50 times the joint torque in N: near toggle'}

# The hydraulic circuit of --actuation hydraulic: not in the paper. A load-sensing pump with
# flow sharing and closed-centre valves. No spec sheet or catalogue could be reached from this
# machine: every value is an assumption, typical of 1.5-2 t machines, with its reasoning;
# Where a value leans on a published figure, the publication is named; the rest are our assumptions.
hydraulics:
  oil:
    density: {value: 870, unit: kg/m^3, symbol: ρ, assumption: "mineral hydraulic oil; Wolfram System Modeler's Hydraulic library gives a general hydraulic oil 850 kg/m^3 (Hydraulic.Media.Oil, its documentation)"}
    bulk_modulus: {value: 1500, unit: MPa, symbol: β, assumption: "effective, hoses and some air included; Wolfram System Modeler's general hydraulic oil has 1.4 GPa (Hydraulic.Media.Oil)"}
    vapour_pressure: {value: 0.005, unit: MPa, symbol: p_v, assumption: "absolute pressure below which a chamber is flagged as cavitating; air comes out of oil well above the vapour pressure"}
  tank_pressure: {value: 0.2, unit: MPa, symbol: p_T, assumption: "back pressure of the return filter and cooler, gauge"}
  pump:
    displacement: {value: 18, unit: cm^3/rev, symbol: V_P, assumption: "about 40 L/min at 2200 rpm: 14 kW at the 21 MPa relief, of the order of a 1-2 t machine's engine (Bobcat's R2-series 1-2 t machines: 10.1 kW at 2200 rpm, Construction Plant News, their preview before Bauma; Bobcat's 2.7 t E26: 15.5 kW, Executive Hire News, September 2011)"}
    speed: {value: 2200, unit: rpm, symbol: n_E, assumption: "rated engine speed of small diesels"}
    efficiency: {value: 0.87, unit: "1", symbol: η_P, assumption: "overall pump efficiency: our assumption (no measured split of a mini excavator's losses was reached from here)"}
    margin: {value: 1.5, unit: MPa, symbol: Δp_LS, assumption: "load-sensing margin: pump pressure above the highest load"}
  reliefs:
    port_pressure: {value: 23, unit: MPa, symbol: p_port, assumption: "port (shock) reliefs set above the 21 MPa main relief"}
    gradient: {value: 60, unit: (L/min)/MPa, symbol: G_r, assumption: "a relief passes 40 L/min with about 0.7 MPa override"}
    make_up: {value: 600, unit: (L/min)/MPa, symbol: G_mu, assumption: "anti-cavitation check valves: tank oil into a chamber below tank pressure, 40 L/min at 0.07 MPa"}
  valves:
    discharge_coefficient: {value: 0.65, unit: "1", symbol: C_d, assumption: "sharp-edged spool orifice; Wolfram System Modeler's Hydraulic library's valves default to 0.62 (Hydraulic.Valves.DirectionalControl, its documentation)"}
    bandwidth: {value: 10, unit: Hz, symbol: f_v, assumption: "first-order spool response of a pilot-operated proportional valve"}
    overlap: {value: 0.1, unit: "1", symbol: u_0, assumption: "dead band: the edges open beyond 10 % of spool stroke, linearly"}
    bypass_closing: {value: 0.5, unit: "1", symbol: u_C, assumption: "an open centre's passage shuts linearly by half the spool's stroke, as the metering edges open (unused with closed centres)"}
    swing: {P_A: {value: 8.7, unit: mm^2, symbol: A_PA1, assumption: "20 L/min at the margin"}, B_T: {value: 6.5, unit: mm^2, symbol: A_BT1, assumption: "P-A times A_B/A_A: at the margin, it passes the rod side's outflow"}, P_B: {value: 8.7, unit: mm^2, symbol: A_PB1, assumption: "as P-A"}, A_T: {value: 11.6, unit: mm^2, symbol: A_AT1, assumption: "P-B times A_A/A_B: at the margin, it passes the cap side's outflow"}, P_T: {value: 0, unit: mm^2, symbol: A_PT1, assumption: "closed centre: no bypass at neutral, on a load-sensing pump, as Bobcat's R2-series 1-2 t machines have (Construction Plant News, their preview before Bauma)"}}
    boom: {P_A: {value: 17.5, unit: mm^2, symbol: A_PA2, assumption: "40 L/min at the margin"}, B_T: {value: 11.8, unit: mm^2, symbol: A_BT2, assumption: "P-A times A_B/A_A: at the margin, it passes the rod side's outflow"}, P_B: {value: 17.5, unit: mm^2, symbol: A_PB2, assumption: "as P-A"}, A_T: {value: 26.0, unit: mm^2, symbol: A_AT2, assumption: "P-B times A_A/A_B: at the margin, it passes the cap side's outflow"}, P_T: {value: 0, unit: mm^2, symbol: A_PT2, assumption: "closed centre: no bypass at neutral, on a load-sensing pump, as Bobcat's R2-series 1-2 t machines have (Construction Plant News, their preview before Bauma)"}}
    stick: {P_A: {value: 17.5, unit: mm^2, symbol: A_PA3, assumption: "40 L/min at the margin"}, B_T: {value: 11.55, unit: mm^2, symbol: A_BT3, assumption: "P-A times A_B/A_A: at the margin, it passes the rod side's outflow"}, P_B: {value: 17.5, unit: mm^2, symbol: A_PB3, assumption: "as P-A"}, A_T: {value: 26.5, unit: mm^2, symbol: A_AT3, assumption: "P-B times A_A/A_B: at the margin, it passes the cap side's outflow"}, P_T: {value: 0, unit: mm^2, symbol: A_PT3, assumption: "closed centre: no bypass at neutral, on a load-sensing pump, as Bobcat's R2-series 1-2 t machines have (Construction Plant News, their preview before Bauma)"}}
    bucket: {P_A: {value: 13.1, unit: mm^2, symbol: A_PA4, assumption: "30 L/min at the margin"}, B_T: {value: 8.65, unit: mm^2, symbol: A_BT4, assumption: "P-A times A_B/A_A: at the margin, it passes the rod side's outflow"}, P_B: {value: 13.1, unit: mm^2, symbol: A_PB4, assumption: "as P-A"}, A_T: {value: 19.85, unit: mm^2, symbol: A_AT4, assumption: "P-B times A_A/A_B: at the margin, it passes the cap side's outflow"}, P_T: {value: 0, unit: mm^2, symbol: A_PT4, assumption: "closed centre: no bypass at neutral, on a load-sensing pump, as Bobcat's R2-series 1-2 t machines have (Construction Plant News, their preview before Bauma)"}}
  seals:
    coulomb: {value: 150, unit: N, symbol: F_C0, assumption: "seal friction at no pressure"}
    coulomb_per_pressure: {value: 25, unit: N/MPa, symbol: c_p, assumption: "a quarter of the 1e-4 N/Pa of a large machine's cylinders (MathWorks' Simscape excavator example, simscape/Excavator-Simscape, Scripts_Data/Excavator_Init_Params.m), for bores a half to a third as large"}
    breakaway: {value: 1.2, unit: "1", symbol: F_S/F_C, assumption: "breakaway 1.2 times Coulomb, as in MathWorks' Simscape excavator example, simscape/Excavator-Simscape, Scripts_Data/Excavator_Init_Params.m"}
    stribeck_velocity: {value: 0.01, unit: m/s, symbol: v_S, assumption: "the breakaway velocity of MathWorks' Simscape excavator example, simscape/Excavator-Simscape, Scripts_Data/Excavator_Init_Params.m"}
    viscous: {value: 2000, unit: N s/m, symbol: b_v, assumption: "less than the 5e3 N s/m of a large machine's cylinders (MathWorks' Simscape excavator example, simscape/Excavator-Simscape, Scripts_Data/Excavator_Init_Params.m)"}
    bristle_stiffness: {value: 300, unit: N/mm, symbol: σ_0, assumption: "LuGre's bristles: a seal's 150-400 N of friction builds over 0.5-1.3 mm of presliding, as elastomer seals deflect and roll (no source reached from this machine; stiffer bristles cost the step its accuracy where the rods start)"}
    leakage: {value: 0.01, unit: (L/min)/MPa, symbol: C_L, assumption: "internal leakage past the piston: 0.2 L/min at 20 MPa"}
  volumes:
    swing: {dead_A: {value: 20, unit: cm^3, symbol: V_0A1, assumption: "dead volume at the cap end"}, dead_B: {value: 20, unit: cm^3, symbol: V_0B1, assumption: "at the rod end"}, hose_A: {value: 70, unit: cm^3, symbol: V_hA1, assumption: "1 m of 3/8 in (9.5 mm) hose"}, hose_B: {value: 70, unit: cm^3, symbol: V_hB1, assumption: "as hose_A"}}
    boom: {dead_A: {value: 25, unit: cm^3, symbol: V_0A2, assumption: "dead volume at the cap end"}, dead_B: {value: 25, unit: cm^3, symbol: V_0B2, assumption: "at the rod end"}, hose_A: {value: 110, unit: cm^3, symbol: V_hA2, assumption: "1.5 m of 3/8 in hose"}, hose_B: {value: 110, unit: cm^3, symbol: V_hB2, assumption: "as hose_A"}}
    stick: {dead_A: {value: 20, unit: cm^3, symbol: V_0A3, assumption: "dead volume at the cap end"}, dead_B: {value: 20, unit: cm^3, symbol: V_0B3, assumption: "at the rod end"}, hose_A: {value: 180, unit: cm^3, symbol: V_hA3, assumption: "2.5 m of 3/8 in hose"}, hose_B: {value: 180, unit: cm^3, symbol: V_hB3, assumption: "as hose_A"}}
    bucket: {dead_A: {value: 20, unit: cm^3, symbol: V_0A4, assumption: "dead volume at the cap end"}, dead_B: {value: 20, unit: cm^3, symbol: V_0B4, assumption: "at the rod end"}, hose_A: {value: 250, unit: cm^3, symbol: V_hA4, assumption: "3.5 m of 3/8 in hose"}, hose_B: {value: 250, unit: cm^3, symbol: V_hB4, assumption: "as hose_A"}}
    pump_line: {value: 300, unit: cm^3, symbol: V_L, assumption: "pump outlet to the valve block: 1.5 m of 1/2 in hose and the block's galleries (a state only with open centres)"}
  cushion:
    stiffness: {value: 10000, unit: N/mm, symbol: k_s, assumption: "end stop: 1 mm past the stroke takes 10 kN"}
    damping: {value: 1.0e+5, unit: N s/m, symbol: c_s, assumption: "end stop damping"}
bucket:
  P_area: {value: 0.11, unit: m^2, symbol: P_área}
  W_f: {value: 0.47, unit: m, symbol: W_f}
  W_r: {value: 0.46, unit: m, symbol: W_r}
  L_b: {value: 0.54, unit: m, symbol: L_b}
soil:
  density: {value: 1200, unit: kg/m^3, symbol: ρ, note: 'sandy loam (Quang, 2000)'}
limits:
  swing:
    value: [-60, 60]
    unit: deg
    symbol: θ_1
    assumption: typical boom-swing range of a 1.5-2 t machine
  boom:
    value: [-30, 70]
    unit: deg
    symbol: θ_2
    assumption: boom from below grade to high lift; eq. 22 keeps α_L inside (0, 180) deg
  stick:
    value: [-155, -30]
    unit: deg
    symbol: θ_3
    assumption: stick from folded to reached-out; eq. 24 keeps α_BR inside (0, 180) deg
  bucket:
    value: [-170, 0]
    unit: deg
    symbol: θ_4
    assumption: bucket from full curl to in line with the stick; eqs. 26-28 close the six-bar linkage
      over it

# The rest of the machine, for tipping, lift charts and the stability margin: not in the paper.
# No spec sheet of the paper's machine could be reached from this machine, so every value is an
# assumption, typical of 1.5-2 t crawler machines, with its reasoning. Points are [x, y] in m in
# the ground frame G: x forward from the slew axis (the blade's side), y up from the ground, in
# the machine's plane of symmetry, at slew 0. Box sizes are [x, y, z] in m: a body's inertia is
# that of a uniform box of its mass (the house turns on the slew; the rest does not move).
whole_machine:
  swing_pin: {value: [0.60, 0.55], unit: m, symbol: "p_0^G", assumption: "point 0 on the house: the swing bracket's pin just ahead of the house front; puts the boom foot (point 1) 0.79 m above the ground"}
  undercarriage:
    mass: {value: 560, unit: kg, symbol: m_U, assumption: "track frame, two rubber tracks, rollers, idlers, travel motors and the slew ring's lower race: about a third of a 1.75 t operating mass"}
    com: {value: [0.0, 0.22], unit: m, symbol: "c_U^G", assumption: "centred between the idlers, at mid-height of the track frame"}
    size: {value: [1.55, 0.45, 1.28], unit: m, symbol: "b_U", assumption: "track length by frame height by overall width"}
    track_gauge: {value: 1.05, unit: m, symbol: g_T, assumption: "centre-to-centre distance of the tracks; with 0.23 m shoes the machine is 1.28 m wide"}
    track_length: {value: 1.55, unit: m, symbol: L_T, assumption: "sprocket-to-idler centres, the track's length on the ground, centred under the slew axis"}
    track_width: {value: 0.23, unit: m, symbol: w_T, assumption: "230 mm rubber track shoes"}
  blade:
    mass: {value: 85, unit: kg, symbol: m_D, assumption: "dozer blade and its arms"}
    com_up: {value: [1.00, 0.40], unit: m, symbol: "c_D,up^G", assumption: "blade raised clear of the ground"}
    com_down: {value: [1.05, 0.20], unit: m, symbol: "c_D,down^G", assumption: "blade lowered until its edge bears on the ground"}
    edge: {value: 1.12, unit: m, symbol: x_D, assumption: "the lowered blade's cutting edge, the tipping line over the front with the blade down"}
    height: {value: 0.28, unit: m, symbol: h_D, assumption: "blade height, for drawing"}
  house:
    mass: {value: 570, unit: kg, symbol: m_H, assumption: "revolving frame, engine, pump, valves, tanks with fluids and the canopy"}
    com: {value: [-0.10, 0.80], unit: m, symbol: "c_H^G", assumption: "near the slew axis, above the slew ring"}
    size: {value: [1.30, 0.60, 1.10], unit: m, symbol: "b_H", assumption: "house length by height by width"}
  counterweight:
    mass: {value: 200, unit: kg, symbol: m_W, assumption: "cast counterweight of a conventional-tail machine"}
    com: {value: [-0.72, 0.70], unit: m, symbol: "c_W^G", assumption: "at the house's rear"}
    size: {value: [0.25, 0.45, 1.00], unit: m, symbol: "b_W", assumption: "counterweight depth by height by width"}
  operator:
    mass: {value: 75, unit: kg, symbol: m_O, assumption: "the 75 kg operator of the operating mass (ISO 6016, as quoted in ISO 16754 and makers' lift-chart notes)"}
    com: {value: [0.0, 1.05], unit: m, symbol: "c_O^G", assumption: "seated over the slew axis"}

# Masses of the bucket's six-bar links and of the cylinders' barrels and rods, for
# `forces --linkage-masses` and `excavator mjcf` (excavator.dynamics.linkage): not in the paper,
# whose links and cylinders carry no mass (the default of every other command). No spec sheet
# could be reached from this machine: each value is an assumption with its reasoning. A
# barrel's centre of mass is along its axis from its cap pin C_k, a rod's from its rod pin
# H_k, a link's from its pin on the stick (B1) or the bucket (B2); each inertia is about the
# centre of mass, across the axis (a uniform bar of the part's length: m L^2 / 12); along the
# axis it is a hundredth of that. Where the cylinders' pins sit on their bodies is the
# `drawing` assumption above: with masses it matters.
linkage_masses:
  link_B1H4:
    mass: {value: 8, unit: kg, symbol: m_B1H4, assumption: "the H-link: two 12 mm steel plates and a cross tube, 0.3 m long"}
    com: {value: 0.15, unit: m, symbol: "l_B1G", assumption: "at the middle of B1-H4"}
    inertia: {value: 0.06, unit: kg m^2, symbol: I_B1H4, assumption: "uniform bar: 8 kg x 0.3^2 / 12"}
  link_B2H4:
    mass: {value: 5, unit: kg, symbol: m_B2H4, assumption: "the dog-bone link: two 12 mm plates, 0.3 m long"}
    com: {value: 0.15, unit: m, symbol: "l_B2G", assumption: "at the middle of B2-H4"}
    inertia: {value: 0.0375, unit: kg m^2, symbol: I_B2H4, assumption: "uniform bar: 5 kg x 0.3^2 / 12"}
  swing:
    barrel_mass: {value: 10, unit: kg, symbol: m_b1, assumption: "steel tube of the 60 mm bore with 8 mm walls, 0.55 m long (7.4 kg), with its cap, head and lugs"}
    barrel_com: {value: 0.28, unit: m, symbol: l_b1, assumption: "half the barrel's length from C1"}
    barrel_inertia: {value: 0.25, unit: kg m^2, symbol: I_b1, assumption: "uniform bar: 10 kg x 0.55^2 / 12"}
    rod_mass: {value: 4.5, unit: kg, symbol: m_r1, assumption: "30 mm steel rod 0.6 m long (3.3 kg), with its piston and eye"}
    rod_com: {value: 0.30, unit: m, symbol: l_r1, assumption: "half the rod's length from H1"}
    rod_inertia: {value: 0.135, unit: kg m^2, symbol: I_r1, assumption: "uniform bar: 4.5 kg x 0.6^2 / 12"}
  boom:
    barrel_mass: {value: 12, unit: kg, symbol: m_b2, assumption: "steel tube of the 70 mm bore with 8 mm walls, 0.6 m long (9.2 kg), with its cap, head and lugs"}
    barrel_com: {value: 0.30, unit: m, symbol: l_b2, assumption: "half the barrel's length from C2"}
    barrel_inertia: {value: 0.36, unit: kg m^2, symbol: I_b2, assumption: "uniform bar: 12 kg x 0.6^2 / 12"}
    rod_mass: {value: 8, unit: kg, symbol: m_r2, assumption: "40 mm steel rod 0.65 m long (6.4 kg), with its piston and eye"}
    rod_com: {value: 0.33, unit: m, symbol: l_r2, assumption: "half the rod's length from H2"}
    rod_inertia: {value: 0.28, unit: kg m^2, symbol: I_r2, assumption: "uniform bar: 8 kg x 0.65^2 / 12"}
  stick:
    barrel_mass: {value: 14, unit: kg, symbol: m_b3, assumption: "steel tube of the 60 mm bore with 8 mm walls, 0.85 m long (11.4 kg), with its cap, head and lugs"}
    barrel_com: {value: 0.42, unit: m, symbol: l_b3, assumption: "half the barrel's length from C3"}
    barrel_inertia: {value: 0.84, unit: kg m^2, symbol: I_b3, assumption: "uniform bar: 14 kg x 0.85^2 / 12"}
    rod_mass: {value: 8, unit: kg, symbol: m_r3, assumption: "35 mm steel rod 0.9 m long (6.8 kg), with its piston and eye"}
    rod_com: {value: 0.45, unit: m, symbol: l_r3, assumption: "half the rod's length from H3"}
    rod_inertia: {value: 0.54, unit: kg m^2, symbol: I_r3, assumption: "uniform bar: 8 kg x 0.9^2 / 12"}
  bucket:
    barrel_mass: {value: 11, unit: kg, symbol: m_b4, assumption: "steel tube of the 60 mm bore with 8 mm walls, 0.65 m long (8.7 kg), with its cap, head and lugs"}
    barrel_com: {value: 0.33, unit: m, symbol: l_b4, assumption: "half the barrel's length from C4"}
    barrel_inertia: {value: 0.39, unit: kg m^2, symbol: I_b4, assumption: "uniform bar: 11 kg x 0.65^2 / 12"}
    rod_mass: {value: 7, unit: kg, symbol: m_r4, assumption: "35 mm steel rod 0.7 m long (5.3 kg), with its piston and eye"}
    rod_com: {value: 0.35, unit: m, symbol: l_r4, assumption: "half the rod's length from H4"}
    rod_inertia: {value: 0.29, unit: kg m^2, symbol: I_r4, assumption: "uniform bar: 7 kg x 0.7^2 / 12"}
