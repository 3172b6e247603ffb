# Bores and pump size of the paper's machine: its digging forces against the pump's shaft
# energy over the move of eq. 33 on the hydraulic circuit (3 s at 1 ms) and how closely
# point 3 follows it. 81 variants: about a minute on two cores.
schema: excavator-study/1
machine: paper
parameters:
  cylinders.boom.bore: {values: [60, 70, 80]}
  cylinders.stick.bore: {values: [50, 60, 70]}
  cylinders.bucket.bore: {values: [50, 60, 70]}
  hydraulics.pump.displacement: {values: [14, 18, 22]}
design: {kind: grid}
outputs: [digging, hydraulic_move]
