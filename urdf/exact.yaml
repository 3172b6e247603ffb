# The eXact machine: the planar model of the front of a Volvo ECR25 Electric whose boom, arm
# and bucket cylinders the eXact project (ETH Zurich, OST, FHNW, SUNCAR AG, Volvo CE, Ewellix)
# replaced by electric linear actuators. Written from the project's public model:
#
#   [C] GitHub xuexianlim/eXactMPC, commit 37ded62c16e9703d75809eb59f88190937983217,
#       Python/excavatorConstants.py: points, masses, centres of mass, moments of inertia,
#       gravity and the ground;
#   [S] the same repository, commit b118d7500d78d628f71ab86d647203760369080d,
#       MATLAB/simulation.m: the actuators' length ranges and the joint ranges, as printed
#       there (radians; written here in degrees, converted exactly).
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
# any axis but the pitch axis, the actuators' force model (their kind is linear: pins and
# stroke), the circuit, the bucket's section and the soil, the house, undercarriage and
# counterweight (no whole_machine), the links' and actuators' masses.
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
    kind: linear
    min_length: {value: 0.905, unit: m, symbol: l_2 min, source: "[S] boom 0.905 - 1.305 m"}
    max_length: {value: 1.305, unit: m, symbol: l_2 max, source: "[S] boom 0.905 - 1.305 m"}
  stick:
    kind: linear
    min_length: {value: 1.046, unit: m, symbol: l_3 min, source: "[S] arm 1.046 - 1.556 m"}
    max_length: {value: 1.556, unit: m, symbol: l_3 max, source: "[S] arm 1.046 - 1.556 m"}
  bucket:
    kind: linear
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
