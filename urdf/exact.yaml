# The eXact machine: the planar model of the front of a Volvo ECR25 Electric whose boom, arm
# and bucket cylinders the eXact project (ETH Zurich, OST, FHNW, SUNCAR AG, Volvo CE, Ewellix)
# replaced by electric linear actuators. Written from the project's public model:
#
#   [C] GitHub xuexianlim/eXactMPC, commit 37ded62c16e9703d75809eb59f88190937983217,
#       Python/excavatorConstants.py: points, masses, centres of mass, moments of inertia,
#       gravity and the ground;
#   [S] the same repository, commit b118d7500d78d628f71ab86d647203760369080d,
#       MATLAB/simulation.m: the actuators' length ranges and the joint ranges, as printed
#       there (radians; written here in degrees, converted exactly);
#   [M] the same repository, commit 335d372c2499c905b50552fc1eb05b42ff0d4bbd,
#       Python/excavatorModel.py: the electric actuators' motor speed per rod speed
#       (2444.16 rad/s per m/s), their efficiency (0.64) and the motor's torque limits for
#       four duties (S1, S2 60 min, S2 30 min, peak) as polynomials in its speed;
#   [B] the production machine's battery, 48 V and 20 kWh: Volvo CE's product manager
#       Lars Arnold, quoted by CONEXPO-CON/AGG News, "Volvo's new electric compact excavator
#       can do everything diesel-powered models can", 28 September 2021.
#
# The repository does not name the machine; the link is the project's name (SUNCAR AG's
# reference page "eXact - Elektrifizierung der Baumaschine der naechsten Generation"). This is
# the eXact machine, not the catalogue ECR25: its model digs about 1.6 m below its ground
# line where the catalogue gives 2.7 m.
#
# [C]'s frames: planar, x forward, y up, origin at the boom foot pin B; the boom's frame has x
# along B->A, the arm's along A->L, the bucket's along L->M, and each joint angle is measured
# from the previous body's x axis, counter-clockwise. These are the package's frames, so the
# joint angles are eXact's alpha, beta and gamma. The names of [C]'s points: C the boom
# actuator's base on the upper frame, D its rod pin on the boom, A the arm pivot, E the arm
# actuator's base on the boom, F its rod pin on the arm's heel, G the bucket actuator's base
# on the arm, J the side link's pivot on the arm, L the bucket pivot, K the bucket link's pin
# on the bucket, M the bucket tip, H the pin joining the links J-H and H-K (0.240 m each).
#
# What [C] and [S] do not publish is absent, not borrowed from the paper's machine: the
# boom's swing (so the swing is fixed, and the bracket carries no mass), the inertia about
# any axis but the pitch axis, a hydraulic circuit (the actuators are electric), the bucket's
# section and the soil, the house, undercarriage and counterweight (no whole_machine), the
# links' and actuators' masses. What the electric actuators need and [M] does not give (the
# motors' and the inverter's efficiency, the rotor's inertia, the battery's resistance, the
# highest motor speed, braking and temperatures) is an assumption, labelled, in `electric`.
# This file is data: it is read with a safe YAML loader and nothing in it is executed.
schema: excavator-pins/1
pins:
  unit: m
  bracket:
    frame: machine
    boom_pin: [0.0, 0.0]    # B, [C]
    C2: [0.135, -0.264]     # C, [C] iBC
  boom:
    boom_pin: [0.0, 0.0]    # B
    stick_pin: [2.050, 0]   # A, [C] bBA
    H2: [1.025, 0.278]      # D, [C] bBD
    C3: [0.977, 0.737]      # E, [C] bBE
  stick:
    stick_pin: [0.0, 0.0]   # A
    bucket_pin: [1.050, 0]  # L, [C] aAL
    H3: [-0.251, 0.158]     # F, [C] aAF
    C4: [-0.134, 0.320]     # G, [C] aAG
    B1: [0.880, 0]          # J, [C] aAJ
  bucket:
    bucket_pin: [0.0, 0.0]  # L
    tooth_tip: [0.567, 0]   # M, [C] lLM
    B2: [-0.014, 0.164]     # K, [C] lLK
  link_B1H4:                # J-H, [C] lenHJ
    B1: [0.0, 0.0]
    H4: [0.240, 0.0]
  link_B2H4:                # K-H, [C] lenHK
    B2: [0.0, 0.0]
    H4: [0.240, 0.0]
gravity: {value: 9.81, unit: m/s^2, symbol: g, source: "[C] g = (0, -9.81)"}
links:
  boom:
    mass: {value: 227.343, unit: kg, symbol: m_2, source: "[C] massBoom"}
    com: {value: [1.025, 0.384], unit: m, source: "[C] bCoMBoom"}
    pitch_inertia: {value: 67.768, unit: kg m^2, symbol: "I_2 (pitch)", source: "[C] moiBoom, about the centre of mass"}
  stick:
    mass: {value: 130.123, unit: kg, symbol: m_3, source: "[C] massArm"}
    com: {value: [0.225, 0.227], unit: m, source: "[C] aCoMArm"}
    pitch_inertia: {value: 30.258, unit: kg m^2, symbol: "I_3 (pitch)", source: "[C] moiArm, about the centre of mass"}
  bucket:
    mass: {value: 53.000, unit: kg, symbol: m_4, source: "[C] massBucket"}
    com: {value: [0.289, 0.166], unit: m, source: "[C] lCoMBucket"}
    pitch_inertia: {value: 3.021, unit: kg m^2, symbol: "I_4 (pitch)", source: "[C] moiBucket, about the centre of mass"}
cylinders:
  boom:
    kind: electric
    lead: {value: 2.5706931245, unit: mm/rev, symbol: p, source: "[M] 2444.16 rad/s of motor per m/s of rod: 2 pi / 2444.16 m per revolution"}
    min_length: {value: 0.905, unit: m, symbol: l_2 min, source: "[S] boom 0.905 - 1.305 m"}
    max_length: {value: 1.305, unit: m, symbol: l_2 max, source: "[S] boom 0.905 - 1.305 m"}
  stick:
    kind: electric
    lead: {value: 2.5706931245, unit: mm/rev, symbol: p, source: "[M] 2444.16 rad/s of motor per m/s of rod: 2 pi / 2444.16 m per revolution"}
    min_length: {value: 1.046, unit: m, symbol: l_3 min, source: "[S] arm 1.046 - 1.556 m"}
    max_length: {value: 1.556, unit: m, symbol: l_3 max, source: "[S] arm 1.046 - 1.556 m"}
  bucket:
    kind: electric
    lead: {value: 2.5706931245, unit: mm/rev, symbol: p, source: "[M] 2444.16 rad/s of motor per m/s of rod: 2 pi / 2444.16 m per revolution"}
    min_length: {value: 0.84, unit: m, symbol: l_4 min, source: "[S] bucket 0.84 - 1.26 m"}
    max_length: {value: 1.26, unit: m, symbol: l_4 max, source: "[S] bucket 0.84 - 1.26 m"}
ground: {value: -0.95737, unit: m, symbol: y_ground, source: "[C] yGround, below B"}
limits:
  boom:
    value: [-27.141010755347097, 62.58417996213982]
    unit: deg
    symbol: α
    source: "[S] -0.4737 - 1.0923 rad"
  stick:
    value: [-148.09813088541517, -29.238036285525908]
    unit: deg
    symbol: β
    source: "[S] -2.5848 - -0.5103 rad"
  bucket:
    value: [-164.20397450654264, 44.91416156030524]
    unit: deg
    symbol: γ
    source: "[S] -2.8659 - 0.7839 rad"
# Not published: a figure-of-eight of eq. 33's form for this machine, in the side view since its
# swing is fixed, from `excavator fit-move --machine exact` (the paper's centre and amplitude
# scaled by the arm, the centre moved until every sample is within reach and the limits).
move:
  centre: {value: [1.78846, 0.158974], unit: m, symbol: '(x0, y0)', assumption: 'eq. 33 scaled to this machine (excavator fit-move)'}
  amplitude: {value: 0.397436, unit: m, symbol: a, assumption: 'eq. 33 scaled to this machine (excavator fit-move)'}

# The electric actuators' motors, screws, inverter and battery. [M] gives the screw's 0.64 and
# the four torque limits (N m, in the motor speed w in rad/s: coefficients of w^0, w^1, ...).
electric:
  braking: regenerative  # assumption: returned power charges the battery ([M] says nothing)
  screw:
    efficiency: {value: 0.64, unit: "1", symbol: η, source: "[M] motorTorque: motor torque = force / (2444.16 x 0.64)"}
    back_efficiency: {value: 0.64, unit: "1", symbol: η_b, assumption: "[M] uses its one figure both ways; kept for a screw driven back by the load, though a screw is in practice less efficient driven back, so what braking returns is an upper bound"}
  motor:
    efficiency: {value: 0.90, unit: "1", symbol: η_m, assumption: "a permanent-magnet servo motor's, shaft to terminals, both ways; not published by eXact, no figure reached from here"}
    rotor_inertia: {value: 1.0e-3, unit: kg m^2, symbol: J_m, assumption: "of the order of a servo motor of 20 N m continuous torque; not published by eXact, no figure reached from here. At this lead it weighs 6,000 kg at each rod (J (2 pi / lead)^2)"}
    max_speed: {value: 495, unit: rad/s, symbol: ω_max, assumption: "where [M]'s S1 fit reaches zero (0.20 m/s of rod): [M] gives its fits without a speed range, and its peak fit rises without end beyond it"}
    S1: {value: [19.9091, -0.0147, 1.7961e-5, -1.4073e-7], unit: N m, symbol: T_S1(ω), source: "[M] motorTorqueLimit, DutyCycle.S1"}
    S2_60: {value: [25.0769, -0.0159, 5.5744e-5, -1.4682e-7, -1.3568e-10], unit: N m, symbol: "T_S2,60(ω)", source: "[M] motorTorqueLimit, DutyCycle.S2_60"}
    S2_30: {value: [30.9119, -0.0105, 5.1865e-5, -2.0433e-7], unit: N m, symbol: "T_S2,30(ω)", source: "[M] motorTorqueLimit, DutyCycle.S2_30"}
    peak: {value: [60.2614, -0.05787, 8.513e-4, -3.7090e-6, 4.0269e-9], unit: N m, symbol: T_peak(ω), source: "[M] motorTorqueLimit, DutyCycle.PEAK"}
  inverter:
    efficiency: {value: 0.97, unit: "1", symbol: η_i, assumption: "a motor inverter's, both ways; not published, no figure reached from here"}
  battery:
    voltage: {value: 48, unit: V, symbol: U_0, source: "[B] a 48-volt system"}
    capacity: {value: 20, unit: kWh, symbol: E_B, source: "[B] total capacity 20 kilowatt hours"}
    resistance: {value: 0.01, unit: ohm, symbol: R_i, assumption: "10 milliohm for a 48 V pack of about 420 Ah; not published, no figure reached from here"}
  thermal:
    ambient: {value: 25, unit: degC, symbol: ϑ_a, assumption: "a temperate day"}
    start: {value: 25, unit: degC, symbol: ϑ_0, assumption: "the motors start cold, at ambient"}
    limit: {value: 155, unit: degC, symbol: ϑ_max, assumption: "the winding's limit of insulation class F; the ratings' minutes do not depend on it, only the temperatures printed do"}
