# The digging forces of the paper's machine over its stick and bucket bores: a quick study
# (ISO 6015 forces at relief, no simulation), the first example of excavator sweep.
schema: excavator-study/1
machine: paper
parameters:
  cylinders.stick.bore: {range: [50, 70]}
  cylinders.bucket.bore: {range: [50, 70]}
design: {kind: grid, points: 3}
outputs: [digging]
