"""Machine logs in the formats machines record: our CSV, Parquet with the same columns, and
ROS 2 MCAP files read as they are recorded, all through the one reader's rules
(``excavator.machine.csv_files``, ``excavator.identification.logs.columns_log``).

An MCAP log needs a mapping file (safe YAML, ``excavator-log-map/1``) that names the topics,
the joints and the fields, with units::

    schema: excavator-log-map/1
    joints:                        # sensor_msgs/msg/JointState
      topic: /joint_states
      names: [swing_joint, boom_joint, arm_joint, bucket_joint]   # theta_1 .. theta_4
      unit: rad                    # or deg
    pressures:                     # any message with a std_msgs/Header ``header``
      topic: /cylinder_pressures
      fields: [swing.cap, boom.cap, stick.cap, bucket.cap,       # pA1 .. pA4
               swing.rod, boom.rod, stick.rod, bucket.rod]       # pB1 .. pB4
      unit: bar                    # or Pa, kPa, MPa

A field is a path of attribute names, each optionally indexed (``data[3]``), read from the
decoded message without any evaluation. Time is each message's ``header.stamp``. The two
topics come at their own rates, and are brought to one clock: evenly spaced samples at the
joint topic's median step, over the time both cover, each topic linearly interpolated
(pressures are smooth at a joint controller's rates; a step of more than twice the median
starts a new segment, as in a CSV log). One line each for a file that is malformed or
truncated, a missing topic, joint or field, stamps missing or going backwards, and a file
whose decompressed chunks exceed MAX_LOG_BYTES.
"""

from __future__ import annotations

import itertools
import math
import re
from pathlib import Path
from typing import Any

import numpy as np

from excavator.budget import require
from excavator.errors import ExcavatorError
from excavator.identification.logs import (
    BYTES_PER_ROW,
    LOG_COLUMNS,
    MAX_LOG_BYTES,
    Log,
    columns_log,
    load_log,
)
from excavator.machine.parameters import Parameters
from excavator.machine.text import read_text, short

__all__ = ["LOG_SUFFIXES", "MAP_SCHEMA", "expand_logs", "read_log"]

LOG_SUFFIXES = (".csv", ".parquet", ".mcap")
MAP_SCHEMA = "excavator-log-map/1"
PRESSURE_UNITS = {"Pa": 1.0, "kPa": 1e3, "bar": 1e5, "MPa": 1e6}
ANGLE_UNITS = {"rad": 1.0, "deg": math.pi / 180}
_FIELD = re.compile(r"^([A-Za-z_][A-Za-z0-9_]{0,63})(?:\[([0-9]{1,6})\])?$")
MAX_LOGS = 100_000


def expand_logs(items: list[Path]) -> list[Path]:
    """The log files of ``items``: files as given, a folder's logs (LOG_SUFFIXES, sorted), a
    glob pattern's matches (sorted; expanded here, never by a shell). One line for an item
    that names nothing."""
    import glob

    found: list[Path] = []
    for item in items:
        text = str(item)
        if item.is_dir():
            logs = sorted(p for p in item.iterdir() if p.suffix in LOG_SUFFIXES and p.is_file())
        elif glob.has_magic(text):
            logs = sorted(Path(p) for p in glob.glob(text) if Path(p).is_file())
        else:
            logs = [item]
        if not logs:
            raise ExcavatorError(f"{short(text)}: no logs (.csv, .parquet or .mcap) there")
        found.extend(logs)
        if len(found) > MAX_LOGS:
            raise ExcavatorError(f"more than {MAX_LOGS:,} logs: split the fleet")
    return found


def read_log(path: Path, params: Parameters, mapping: Path | None = None) -> Log:
    """The Log of a CSV, Parquet or MCAP (with its ``mapping``) file: one line for anything
    wrong, naming the file."""
    if path.suffix == ".parquet":
        return columns_log(_parquet_columns(path), params, path)
    if path.suffix == ".mcap":
        if mapping is None:
            raise ExcavatorError(f"{path}: an MCAP log needs --map, the file naming its topics")
        return columns_log(_mcap_columns(path, _read_map(mapping)), params, path)
    return load_log(path, params)


def _parquet_columns(path: Path) -> dict[str, np.ndarray]:
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        meta = pq.read_metadata(path)
        require(meta.num_rows * BYTES_PER_ROW, f"{path}: a log of {meta.num_rows:,} rows")
        table = pq.read_table(path)
    except (OSError, pa.ArrowException) as error:
        raise ExcavatorError(f"{path}: not a readable Parquet file ({_first(error)})") from None
    columns = {}
    for name in table.column_names:
        column = table.column(name)
        if not pa.types.is_floating(column.type) and not pa.types.is_integer(column.type):
            raise ExcavatorError(f"{path}: column {short(name)}: must be numbers")
        columns[name] = column.to_numpy(zero_copy_only=False).astype(float)
    return columns


def _first(error: BaseException) -> str:
    return (str(error).splitlines() or [type(error).__name__])[0][:120]


def _read_map(path: Path) -> dict[str, Any]:
    """The checked mapping file (module docstring)."""
    from excavator.machine.safe_yaml import parse

    text = read_text(path, 1 << 16, "log map", ExcavatorError)
    try:
        raw = parse(path, text)
    except ExcavatorError as error:
        raise ExcavatorError(str(error).replace("parameter file", "log map")) from None
    if raw.get("schema") != MAP_SCHEMA:
        raise ExcavatorError(f"{path}: schema: must be {MAP_SCHEMA!r}")
    for section, key, count, units in (
        ("joints", "names", 4, ANGLE_UNITS),
        ("pressures", "fields", 8, PRESSURE_UNITS),
    ):
        part = raw.get(section)
        if not isinstance(part, dict) or set(part) != {"topic", key, "unit"}:
            raise ExcavatorError(f"{path}: {section}: must have topic, {key} and unit")
        names = part[key]
        if not isinstance(part["topic"], str) or not isinstance(names, list) or len(names) != count:
            raise ExcavatorError(f"{path}: {section}.{key}: must list {count} names")
        if not all(isinstance(n, str) and n for n in names):
            raise ExcavatorError(f"{path}: {section}.{key}: names are strings")
        if part["unit"] not in units:
            raise ExcavatorError(f"{path}: {section}.unit: must be one of {', '.join(units)}")
        if section == "pressures":
            for field in names:
                if not all(_FIELD.match(p) for p in field.split(".")):
                    raise ExcavatorError(f"{path}: pressures.fields: {short(field)} is no field")
    return raw


def _mcap_columns(path: Path, mapping: dict[str, Any]) -> dict[str, np.ndarray]:
    from mcap.exceptions import McapError
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    joints, pressures = mapping["joints"], mapping["pressures"]
    try:
        with open(path, "rb") as stream:
            reader = make_reader(stream, decoder_factories=[DecoderFactory()])
            _check_size(path, reader)
            topics = [joints["topic"], pressures["topic"]]
            samples: dict[str, list[Any]] = {topic: [] for topic in topics}
            for _, channel, _, message in reader.iter_decoded_messages(topics=topics):
                samples[channel.topic].append(message)
    except ExcavatorError:
        raise
    except OSError as error:
        raise ExcavatorError(f"{path}: cannot read: {error.strerror}") from None
    except (McapError, EOFError, ValueError, KeyError, IndexError) as error:
        raise ExcavatorError(
            f"{path}: not a complete MCAP file, truncated or malformed ({_first(error)})"
        ) from None
    for topic, messages in samples.items():
        if not messages:
            raise ExcavatorError(f"{path}: no messages on the topic {short(topic)}")
    t_q, q = _joint_samples(path, joints, samples[joints["topic"]])
    t_p, p = _pressure_samples(path, pressures, samples[pressures["topic"]])
    return _one_clock(path, t_q, q, t_p, p)


def _check_size(path: Path, reader: Any) -> None:
    """The decompressed size of the file's chunks, from its summary, within MAX_LOG_BYTES."""
    summary = reader.get_summary()
    if summary is None:
        raise ExcavatorError(f"{path}: not a complete MCAP file, truncated or malformed")
    size = sum(index.uncompressed_size for index in summary.chunk_indexes)
    if size > MAX_LOG_BYTES:
        raise ExcavatorError(
            f"{path}: {size / 2**20:.1f} MiB decompressed, over the {MAX_LOG_BYTES / 2**20:.1f} "
            "MiB a log may have"
        )
    messages = summary.statistics.message_count if summary.statistics else 0
    require(messages * BYTES_PER_ROW, f"{path}: a log of {messages:,} messages")


def _stamp(path: Path, topic: str, message: Any) -> float:
    try:
        stamp = message.header.stamp
        return float(stamp.sec) + 1e-9 * float(stamp.nanosec)
    except AttributeError:
        raise ExcavatorError(f"{path}: {short(topic)}: messages without header stamps") from None


def _times(path: Path, topic: str, messages: list[Any]) -> np.ndarray:
    t = np.array([_stamp(path, topic, m) for m in messages])
    if (np.diff(t) <= 0).any():
        i = int(np.argmax(np.diff(t) <= 0)) + 1
        raise ExcavatorError(
            f"{path}: {short(topic)}: message {i + 1}'s stamp {t[i]:.9f} s is not after the "
            f"one before ({t[i - 1]:.9f} s)"
        )
    return t


def _joint_samples(path: Path, joints: dict[str, Any], messages: list[Any]) -> tuple[Any, Any]:
    topic, scale = joints["topic"], ANGLE_UNITS[joints["unit"]]
    q = np.empty((len(messages), 4))
    for i, message in enumerate(messages):
        names = list(getattr(message, "name", []))
        for k, joint in enumerate(joints["names"]):
            if joint not in names:
                raise ExcavatorError(
                    f"{path}: {short(topic)}: message {i + 1} has no joint {short(joint)}"
                )
            q[i, k] = message.position[names.index(joint)] * scale
    return _times(path, topic, messages), q


def _pressure_samples(
    path: Path, pressures: dict[str, Any], messages: list[Any]
) -> tuple[Any, Any]:
    topic, scale = pressures["topic"], PRESSURE_UNITS[pressures["unit"]]
    p = np.empty((len(messages), 8))
    for i, message in enumerate(messages):
        for k, field in enumerate(pressures["fields"]):
            p[i, k] = _field(path, topic, message, field) * scale
    return _times(path, topic, messages), p


def _field(path: Path, topic: str, message: Any, field: str) -> float:
    """The value at ``field`` (attribute names, each optionally indexed) of ``message``."""
    value = message
    for part in field.split("."):
        match = _FIELD.match(part)
        assert match is not None  # checked with the mapping
        try:
            value = getattr(value, match[1])
            if match[2] is not None:
                value = value[int(match[2])]
        except (AttributeError, IndexError, TypeError):
            raise ExcavatorError(f"{path}: {short(topic)}: no field {short(field)}") from None
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ExcavatorError(f"{path}: {short(topic)}: {short(field)} is not a number") from None


def _one_clock(
    path: Path, t_q: np.ndarray, q: np.ndarray, t_p: np.ndarray, p: np.ndarray
) -> dict[str, np.ndarray]:
    """Both topics on one clock (module docstring): the joints' median step, over the time
    both cover, each segment of the joint topic apart."""
    step = float(np.median(np.diff(t_q))) if len(t_q) > 1 else 0.0
    start, stop = max(t_q[0], t_p[0]), min(t_q[-1], t_p[-1])
    if not step > 0 or stop - start < 2 * step:
        raise ExcavatorError(f"{path}: the joint and pressure topics share no time")
    cuts = [0, *(np.flatnonzero(np.diff(t_q) > 2 * step) + 1), len(t_q)]
    times = []
    for a, b in itertools.pairwise(cuts):
        low, high = max(t_q[a], start), min(t_q[b - 1], stop)
        if high > low:
            times.append(low + step * np.arange(int(np.floor((high - low) / step + 1e-9)) + 1))
    t = np.concatenate(times)
    columns = {"t": t}
    names = LOG_COLUMNS[1:]
    for k, name in enumerate(names[:4]):
        columns[name] = np.interp(t, t_q, q[:, k])
    for k, name in enumerate(names[4:]):
        columns[name] = np.interp(t, t_p, p[:, k])
    return columns
