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
