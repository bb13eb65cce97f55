"""rosbag2 (Jazzy, MCAP storage) logging of CDR messages, with crash recovery."""

from __future__ import annotations

import io
import os
import shutil
import struct
import threading
from pathlib import Path
from typing import Any, Iterator, Mapping, NamedTuple

import yaml
from mcap.exceptions import EndOfFile
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap.well_known import MessageEncoding, Profile, SchemaEncoding
from mcap.writer import CompressionType, Writer

from sph_ros.io.messages import msgdef, type_hash

_INFINITE = {"sec": 9223372036, "nsec": 854775807}
#: rosbag2 v9 QoS profile used unless ``add_topic(qos=...)`` overrides keys.
DEFAULT_QOS = {
    "history": "keep_last", "depth": 10, "reliability": "reliable", "durability": "volatile",
    "deadline": _INFINITE, "lifespan": _INFINITE, "liveliness": "automatic",
    "liveliness_lease_duration": _INFINITE, "avoid_ros_namespace_conventions": False,
}
_COMPRESSION = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}
_MAGIC = b"\x89MCAP0\r\n"
#: MCAP metadata record (written first) holding the log time of t = 0, in ns since the epoch.
TIME_ORIGIN = "sph_ros_time_origin"


class _NoAliasDumper(getattr(yaml, "CSafeDumper", yaml.SafeDumper)):  # libyaml's emitter where PyYAML has it
    def ignore_aliases(self, data: Any) -> bool:  # (the bag's metadata: 70 ms a run in the pure-Python one)
        return True


def _dump(obj: Any) -> str:
    return yaml.dump(obj, Dumper=_NoAliasDumper, sort_keys=False)


class LoggedMessage(NamedTuple):
    topic: str
    type_name: str
    log_time: int  # ns since the log's time origin (for an sph_ros log: simulated time)
    data: bytes


class _FlushingFile:
    """Write-only file whose every write reaches the OS at once (finished chunks survive a kill)."""

    def __init__(self, path: Path):
        self._f = open(path, "wb")

    def write(self, data: bytes) -> int:
        n = self._f.write(data)
        self._f.flush()
        return n

    def tell(self) -> int:
        return self._f.tell()

    def close(self) -> None:
        self._f.close()


class Rosbag2Log:
    """Writes ``folder/metadata.yaml`` and ``folder/<name>_0.mcap`` (profile ros2, cdr).

    A message written at time ``t`` gets the log time ``time_origin_ns + t``: with the wall-clock time
    the run started as origin, ``ros2 bag info`` shows a date, not 1970. The origin is the file's
    first record, so that ``read_messages`` gives times from it even for a bag cut off by a kill."""

    def __init__(self, folder: str | os.PathLike, *, name: str | None = None,
                 chunk_size: int = 1 << 20, compression: str = "zstd", time_origin_ns: int = 0):
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.path = self.folder / f"{name or self.folder.name}_0.mcap"
        if self.path.exists():
            raise FileExistsError(self.path)
        self._lock = threading.Lock()
        self._file = _FlushingFile(self.path)
        self._writer = Writer(self._file, chunk_size=chunk_size, compression=_COMPRESSION[compression])
        self._writer.start(profile=Profile.ROS2, library="sph_ros")
        self.time_origin_ns = int(time_origin_ns)
        self._writer.add_metadata(TIME_ORIGIN, {"ns": str(self.time_origin_ns)})
        self._topics: dict[str, dict[str, Any]] = {}  # topic -> {type, qos, channel, count}
        self._schemas: dict[str, int] = {}
        self._t_min: int | None = None
        self._t_last = 0
        self._closed = False
        self._write_metadata()

    def add_topic(self, topic: str, type_name: str, qos: Mapping[str, Any] | None = None) -> None:
        """Declare a topic; ``qos`` overrides keys of :data:`DEFAULT_QOS`. Re-adding is a no-op."""
        with self._lock:
            if topic in self._topics:
                if self._topics[topic]["type"] != type_name:
                    raise ValueError(f"{topic} already added as {self._topics[topic]['type']}")
                return
            if type_name not in self._schemas:
                self._schemas[type_name] = self._writer.register_schema(
                    type_name, SchemaEncoding.ROS2, msgdef(type_name).encode())
            profile = {**DEFAULT_QOS, **(qos or {})}
            meta = {"offered_qos_profiles": _dump([profile]).strip(),
                    "topic_type_hash": type_hash(type_name)}
            channel = self._writer.register_channel(topic, MessageEncoding.CDR, self._schemas[type_name], meta)
            self._topics[topic] = {"type": type_name, "qos": profile, "channel": channel, "count": 0}

    def write(self, topic: str, t: float, cdr: bytes) -> None:
        """Log CDR bytes at simulated time ``t`` >= 0 seconds (log and publish time: origin + t); ``t``
        must not decrease."""
        self._write_ns(topic, self.time_origin_ns + round(t * 1e9), cdr)

    def _write_ns(self, topic: str, ns: int, cdr: bytes) -> None:
        with self._lock:
            if self._closed:
                raise ValueError("log is closed")
            if ns < self._t_last:
                raise ValueError(f"time went backwards on {topic}: {ns} ns < {self._t_last} ns")
            info = self._topics[topic]
            self._writer.add_message(info["channel"], log_time=ns, data=cdr, publish_time=ns,
                                     sequence=info["count"])
            info["count"] += 1
            self._t_last = ns
            if self._t_min is None:
                self._t_min = ns

    def flush(self) -> None:
        """Write the current chunk to disk and refresh metadata.yaml."""
        with self._lock:
            self._writer._Writer__finalize_chunk()  # no public API for this in mcap 1.6
            self._write_metadata()

    def close(self) -> None:
        """Finish the MCAP (summary, footer) and write the final metadata.yaml. Idempotent."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
            self._writer._Writer__finalize_chunk()
            info = self._bag_info()
            self._writer.add_metadata("rosbag2", {"serialized_metadata": _dump(info),
                                                "ros_distro": "jazzy"})
            self._writer.finish()
            self._file.close()
            self._write_metadata(info)

    def __enter__(self) -> Rosbag2Log:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _bag_info(self) -> dict[str, Any]:
        start = self._t_min or 0
        duration = self._t_last - start if self._t_min is not None else 0
        count = sum(i["count"] for i in self._topics.values())
        return {
            "version": 9, "storage_identifier": "mcap",
            "duration": {"nanoseconds": duration},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": count,
            "topics_with_message_count": [
                {"topic_metadata": {"name": topic, "type": i["type"], "serialization_format": "cdr",
                                    "offered_qos_profiles": [i["qos"]],
                                    "type_description_hash": type_hash(i["type"])},
                 "message_count": i["count"]}
                for topic, i in self._topics.items()],
            "compression_format": "", "compression_mode": "",
            "relative_file_paths": [self.path.name],
            "files": [{"path": self.path.name, "starting_time": {"nanoseconds_since_epoch": start},
                       "duration": {"nanoseconds": duration}, "message_count": count}],
            "custom_data": None, "ros_distro": "jazzy",
        }

    def _write_metadata(self, info: dict[str, Any] | None = None) -> None:
        tmp = self.folder / "metadata.yaml.tmp"
        tmp.write_text(_dump({"rosbag2_bagfile_information": info or self._bag_info()}))
        os.replace(tmp, self.folder / "metadata.yaml")


def _mcap_file(folder: str | os.PathLike) -> Path:
    files = sorted(Path(folder).glob("*.mcap"))
    if len(files) != 1:
        raise FileNotFoundError(f"expected one .mcap in {folder}, found {len(files)}")
    return files[0]


_DATA_RECORDS = (Schema, Channel, Message, Metadata)
#: Records decoded by the scan: schema, channel, message, chunk, metadata (the time origin).
_DECODED_OPCODES = (0x03, 0x04, 0x05, 0x06, 0x0C)
_END_OPCODES = (0x02, 0x0F)  # footer, data end: the summary section follows
_KNOWN_OPCODES = set(range(0x01, 0x11))


class Salvage(NamedTuple):
    """Where a scan of a bag stopped: after `chunks` whole chunks and `messages` messages, at byte
    `offset` of `size`; `reason` is None when the data section ended (or the file stopped between two
    records, as a killed run leaves it)."""

    offset: int
    size: int
    chunks: int
    messages: int
    reason: str | None


def _scan(path: Path, salvage: bool,
          out: list | None = None) -> Iterator[Schema | Channel | Message | Metadata]:
    """Schema, channel, message and metadata records of the data section, record by record: a cut-off
    tail is left out; a record that fails to decode (a bad CRC, a chunk that does not decompress, a length that
    runs past the end) ends the scan there when `salvage` (everything before it is yielded, the
    Salvage appended to `out`), else raises ValueError naming the offset."""
    size = path.stat().st_size
    chunks = messages = 0
    reason = None
    with open(path, "rb") as f:
        if f.read(8) != _MAGIC:
            raise ValueError(f"{path} is not an MCAP file")
        pos = 8
        while pos + 9 <= size:
            f.seek(pos)
            opcode, length = struct.unpack("<BQ", f.read(9))
            if opcode in _END_OPCODES:
                break
            if opcode not in _KNOWN_OPCODES:
                reason = f"unreadable record (opcode 0x{opcode:02x}) at byte {pos}"
                break
            if pos + 9 + length > size:  # cut off (a killed writer), or a corrupt length
                if length > size:
                    reason = f"record at byte {pos} claims {length} bytes, more than the file holds"
                break
            body = f.read(length)
            if opcode in _DECODED_OPCODES:
                try:
                    recs = []
                    reader = StreamReader(io.BytesIO(_MAGIC + struct.pack("<BQ", opcode, length) + body),
                                          validate_crcs=True)
                    try:
                        for rec in reader.records:
                            recs.append(rec)
                    except EndOfFile:
                        pass
                except Exception as e:  # noqa: BLE001 (mcap raises several kinds for a bad record)
                    what = f"chunk {chunks + 1}" if opcode == 0x06 else "record"
                    reason = f"{what} at byte {pos} is corrupt ({type(e).__name__}: {e})"
                    if not salvage:
                        raise ValueError(f"{path}: {reason}") from e
                    break
                chunks += opcode == 0x06
                for rec in recs:
                    if isinstance(rec, _DATA_RECORDS):
                        messages += isinstance(rec, Message)
                        yield rec
            pos += 9 + length
    if out is not None:
        out.append(Salvage(pos, size, chunks, messages, reason))


def _records(folder: str | os.PathLike) -> Iterator[Schema | Channel | Message | Metadata]:
    """Schema, channel, message and metadata records of the complete part of a (possibly truncated)
    bag; a record that cannot be read raises ValueError."""
    yield from _scan(_mcap_file(folder), salvage=False)


def time_origin(folder: str | os.PathLike) -> int:
    """The log time of t = 0 (ns since the epoch); 0 for a bag written without one. The origin is the
    bag's first record: the scan salvages (a damaged later chunk does not hide it)."""
    for rec in _scan(_mcap_file(folder), salvage=True):
        if isinstance(rec, Metadata) and rec.name == TIME_ORIGIN:
            return int(rec.metadata["ns"])
        if isinstance(rec, Message):
            break
    return 0


def read_messages(folder: str | os.PathLike) -> Iterator[LoggedMessage]:
    """All messages of the bag in file order, up to the last complete chunk if it was cut off; log
    times count from the bag's time origin."""
    origin = time_origin(folder)
    schemas: dict[int, str] = {}
    channels: dict[int, tuple[str, str]] = {}
    for rec in _records(folder):
        if isinstance(rec, Schema):
            schemas[rec.id] = rec.name
        elif isinstance(rec, Channel):
            channels[rec.id] = (rec.topic, schemas[rec.schema_id])
        elif isinstance(rec, Message):
            yield LoggedMessage(*channels[rec.channel_id], rec.log_time - origin, rec.data)


class Recovered(int):
    """recover()'s answer: the number of messages kept (an int), and where the scan stopped."""

    salvage: Salvage

    def __new__(cls, salvage: Salvage):
        self = super().__new__(cls, salvage.messages)
        self.salvage = salvage
        return self

    @property
    def complete(self) -> bool:
        """True when nothing unreadable was met (a cut-off tail is not counted as damage)."""
        return self.salvage.reason is None

    def describe(self) -> str:
        s = self.salvage
        kept = f"kept {s.messages} messages in {s.chunks} chunks"
        if s.reason:
            return f"{kept}; stopped at byte {s.offset} of {s.size}: {s.reason}; what follows is lost"
        return f"{kept}; read to byte {s.offset} of {s.size}" + ("" if s.offset >= s.size else
                                                                " (the rest was cut off)")


def recover(folder: str | os.PathLike) -> Recovered:
    """Rewrite a cut-off or damaged bag as a valid MCAP plus metadata.yaml, keeping every chunk before
    the first one that cannot be read; returns the message count kept (an int: Recovered, whose
    describe() and .salvage say where and why the scan stopped)."""
    src = _mcap_file(folder)
    tmp = Path(folder) / ".recover"
    shutil.rmtree(tmp, ignore_errors=True)
    schemas: dict[int, str] = {}
    channels: dict[int, str] = {}
    count = 0
    report: list[Salvage] = []
    # The rewritten bag gets the same time origin (its own first record); the old origin record and
    # any other metadata are not copied, and message log times are kept as written (origin + t).
    with Rosbag2Log(tmp, name=src.stem.removesuffix("_0"), time_origin_ns=time_origin(folder)) as log:
        for rec in _scan(src, salvage=True, out=report):
            if isinstance(rec, Schema):
                schemas[rec.id] = rec.name
            elif isinstance(rec, Channel):
                if rec.schema_id not in schemas:
                    continue
                qos = yaml.safe_load(rec.metadata.get("offered_qos_profiles", "")) or [{}]
                log.add_topic(rec.topic, schemas[rec.schema_id], qos[0])
                channels[rec.id] = rec.topic
            elif isinstance(rec, Message) and rec.channel_id in channels:
                log._write_ns(channels[rec.channel_id], rec.log_time, rec.data)
                count += 1
    os.replace(log.path, src)
    os.replace(tmp / "metadata.yaml", Path(folder) / "metadata.yaml")
    tmp.rmdir()
    return Recovered(report[0]._replace(messages=count))
