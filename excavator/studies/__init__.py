"""Studies at scale: design sweeps of a machine's parameters (``design``, ``outputs``,
``sweep``), their results in Parquet (``results``), and where their tasks run, on Dask
(``runner``). The ``[scale]`` extra: dask[distributed] and pyarrow."""
