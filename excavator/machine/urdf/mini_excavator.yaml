# The mini hydraulic excavator of the paper "Dynamic modelling of the manipulator of a
# mini-hydraulic excavator in load condition": the one parameter file that both
# urdf/excavator.urdf.xacro and the Python package read.
#
# Every entry is {value, unit, symbol}: `symbol` is the paper's, `unit` is checked on load.
# Entries marked `assumption:` are not in the paper; the text says why the value was chosen.
# Table 1 and Table 2 are copied verbatim. Angles are in degrees, as in the paper.
# This file is data: it is read with a safe YAML loader and nothing in it is executed.
schema: excavator-parameters/1

gravity: {value: 9.81, unit: m/s^2, symbol: g, assumption: "standard gravity to 3 digits; eq. 16 names g without a value"}

# Table 1: joint-to-joint geometry of the chain (Figure 5, eqs. 34-39).
chain:
  l_01: {value: 0.25, unit: m, symbol: l_01}
  delta_L3: {value: 73.12, unit: deg, symbol: δ_L3}
  l_12: {value: 2.07, unit: m, symbol: l_12}
  l_23: {value: 1.05, unit: m, symbol: l_23}
  l_34: {value: 0.71, unit: m, symbol: l_34}

# Table 1 (centre-of-mass distances and angles) and Table 2 (masses, inertia tensors).
# inertia is [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] about the link's centre of mass in the link frame;
# the products are read as the tensor's off-diagonal entries (the URDF convention).
# com_side: +1 puts the centre of mass on the +y side of the link's x axis (assumption).
links:
  base:
    mass: {value: 31.87, unit: kg, symbol: m_1}
    com_distance: {value: 0.12, unit: m, symbol: l_0CG1}
    com_angle: {value: 34.24, unit: deg, symbol: α_1}
    com_side: {value: 1, unit: "1", symbol: "sign(α_1)", assumption: "the swing bracket's mass lies above its pin, towards the boom foot (point 1 is above point 0)"}
    inertia: {value: [0.66, 0.47, 0.69, -0.05, 0.02, -0.04], unit: kg m^2, symbol: I_1}
  boom:
    mass: {value: 175.48, unit: kg, symbol: m_2}
    com_distance: {value: 1.03, unit: m, symbol: l_1CG2}
    com_angle: {value: 14.53, unit: deg, symbol: α_2}
    com_side: {value: 1, unit: "1", symbol: "sign(α_2)", assumption: "a bent (banana) boom's centre of mass lies above the chord between its pins"}
    inertia: {value: [6.81, 76.55, 82.00, -0.95, 0, 0], unit: kg m^2, symbol: I_2}
  stick:
    mass: {value: 50.54, unit: kg, symbol: m_3}
    com_distance: {value: 0.35, unit: m, symbol: l_2CG3}
    com_angle: {value: 11.53, unit: deg, symbol: α_3}
    com_side: {value: 1, unit: "1", symbol: "sign(α_3)", assumption: "the stick's rear extension and the cylinder lugs are on its top (+y) side"}
    inertia: {value: [0.54, 9.01, 9.36, -1.16, 0, 0], unit: kg m^2, symbol: I_3}
  bucket:
    mass: {value: 42.56, unit: kg, symbol: m_4}
    com_distance: {value: 0.29, unit: m, symbol: l_3CG4}
    com_angle: {value: 26.66, unit: deg, symbol: α_4}
    com_side: {value: 1, unit: "1", symbol: "sign(α_4)", assumption: "the shell bulges to the +y side of the pin-to-tooth chord, below it in the carry pose, so that it holds the soil"}
    inertia: {value: [1.46, 3.03, 2.30, -0.08, 0, 0], unit: kg m^2, symbol: I_4}

# Table 1: the cylinder triangles of Figure 2 (eqs. 20-29). Bore, rod and the pin-to-pin
# lengths at the end stops are not in the paper: they are assumptions for a 1.5-2 t machine
# (the README says where their orders of magnitude come from). The end stops are the lengths
# of eqs. 20-29 at the joint limits, rounded outwards to 5 mm: the limits are where the
# cylinders bottom out.
cylinders:
  swing:
    l_0C1: {value: 0.86, unit: m, symbol: l_0C1}
    l_0H1: {value: 0.27, unit: m, symbol: l_0H1}
    delta_BA: {value: 98.09, unit: deg, symbol: δ_BA}
    bore: {value: 60, unit: mm, symbol: D_1, assumption: "swing cylinders of 1.5-2 t machines: 55-65 mm"}
    rod: {value: 30, unit: mm, symbol: d_1, assumption: "rod about half the bore"}
    min_length: {value: 0.665, unit: m, symbol: l_1 min, assumption: "eq. 21 at the swing limit"}
    max_length: {value: 1.120, unit: m, symbol: l_1 max, assumption: "eq. 21 at the swing limit"}
  boom:
    l_1C2: {value: 0.30, unit: m, symbol: l_1C2}
    l_1H2: {value: 0.93, unit: m, symbol: l_1H2}
    delta_L1: {value: 36.40, unit: deg, symbol: δ_L1}
    delta_L2: {value: 16.73, unit: deg, symbol: δ_L2}
    bore: {value: 70, unit: mm, symbol: D_2, assumption: "boom cylinders of 1.5-2 t machines: 65-75 mm"}
    rod: {value: 40, unit: mm, symbol: d_2, assumption: "rod a little over half the bore, for buckling"}
    min_length: {value: 0.725, unit: m, symbol: l_2 min, assumption: "eq. 23 at the boom limit"}
    max_length: {value: 1.180, unit: m, symbol: l_2 max, assumption: "eq. 23 at the boom limit"}
  stick:
    l_2C3: {value: 1.22, unit: m, symbol: l_2C3}
    l_2H3: {value: 0.28, unit: m, symbol: l_2H3}
    delta_BR1: {value: 34.62, unit: deg, symbol: δ_BR1}
    delta_BR2: {value: 145.59, unit: deg, symbol: δ_BR2}
    bore: {value: 60, unit: mm, symbol: D_3, assumption: "arm cylinders of 1.5-2 t machines: 55-65 mm"}
    rod: {value: 35, unit: mm, symbol: d_3, assumption: "rod a little over half the bore"}
    min_length: {value: 0.985, unit: m, symbol: l_3 min, assumption: "eq. 25 at the stick limit"}
    max_length: {value: 1.480, unit: m, symbol: l_3 max, assumption: "eq. 25 at the stick limit"}
  bucket:
    l_3B1: {value: 0.16, unit: m, symbol: l_3B1}
    l_3B2: {value: 0.15, unit: m, symbol: l_3B2}
    l_B1H4: {value: 0.30, unit: m, symbol: l_B1H4}
    l_B2H4: {value: 0.30, unit: m, symbol: l_B2H4}
    l_C4B1: {value: 0.95, unit: m, symbol: l_C4B1}
    delta_C1: {value: 2.95, unit: deg, symbol: δ_C1}
    delta_C2: {value: 97.49, unit: deg, symbol: δ_C2}
    delta_C3: {value: 12.62, unit: deg, symbol: δ_C3}
    bore: {value: 60, unit: mm, symbol: D_4, assumption: "bucket cylinders of 1.5-2 t machines: 50-60 mm"}
    rod: {value: 35, unit: mm, symbol: d_4, assumption: "rod a little over half the bore"}
    min_length: {value: 0.780, unit: m, symbol: l_4 min, assumption: "eq. 29 at the bucket limit"}
    max_length: {value: 1.185, unit: m, symbol: l_4 max, assumption: "eq. 29 at the bucket limit"}

# The hydraulic circuit: not in the paper.
circuit:
  relief_pressure: {value: 21, unit: MPa, symbol: p_relief, assumption: "main relief of 1.5-2 t machines: 20-24 MPa"}
  toggle_threshold: {value: 0.02, unit: m/rad, symbol: "|dl/dq| min", assumption: "a cylinder whose lever arm |dl/dq| is under 2 cm needs over 50 times the joint torque in N: near toggle"}

# Section LOAD ON THE BUCKET (eqs. 30-31): SAE J296 / CECE bucket dimensions and the soil.
bucket:
  P_area: {value: 0.11, unit: m^2, symbol: P_área}
  W_f: {value: 0.47, unit: m, symbol: W_f}
  W_r: {value: 0.46, unit: m, symbol: W_r}
  L_b: {value: 0.54, unit: m, symbol: L_b}
soil:
  density: {value: 1200, unit: kg/m^3, symbol: ρ, note: "sandy loam (Quang, 2000)"}

# Joint limits: not in the paper. They enclose the move operation (the ranges on the docs' conventions page) with
# margin and stay clear of every cylinder's dead centre and of the six-bar's toggle.
limits:
  swing: {value: [-60, 60], unit: deg, symbol: θ_1, assumption: "typical boom-swing range of a 1.5-2 t machine"}
  boom: {value: [-30, 70], unit: deg, symbol: θ_2, assumption: "boom from below grade to high lift; eq. 22 keeps α_L inside (0, 180) deg"}
  stick: {value: [-155, -30], unit: deg, symbol: θ_3, assumption: "stick from folded to reached-out; eq. 24 keeps α_BR inside (0, 180) deg"}
  bucket: {value: [-170, 0], unit: deg, symbol: θ_4, assumption: "bucket from full curl to in line with the stick; eqs. 26-28 close the six-bar linkage over it"}

# Where the swing cylinder's rod pin sits on the bracket, for drawing only. Eqs. 20-29 fix only
# the angle between the two sides of each triangle. For the boom and the stick the split of
# delta_L1 - delta_L2 and delta_BR1 + delta_BR2 places the pins (delta_L2: 1-H2 below the boom's
# chord; delta_BR1: 2-C3 from the chord 2-1, a convention of ours, as the paper's Figure 2 is
# lost); for the swing, this angle of 0-H1 on the bracket, about y from x1 towards -z1, does.
drawing:
  swing_H1: {value: -71.91, unit: deg, symbol: "∠(x_1, 0H_1)", assumption: "lug on the bracket's side; puts C_1 behind the pin"}
